#!/usr/bin/python3
"""Runs the ablation study of configs/ablation/variants.yaml (issue 16).

  ablation.py VARIANTS OUT [--seeds N] [--only NAME ...] [--cli PATH] [--jobs N]

For each variant: lays its keys over the base config (maps merged, anything
else replaced), sets the seed count, writes OUT/<variant>/config.yaml and runs
`coexplore study` into OUT/<variant>/study (resumable: a finished trial is not
run again). Then writes the table (python/ablation_summary.py). Commands run
from an argument vector, never through a shell.
"""
import argparse
import copy
import os
import re
import subprocess
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
NAME = re.compile(r"^[A-Za-z0-9_.+-]+$")


def overlay(base, keys):
    """base with `keys` laid over it: maps merge key by key, other values replace."""
    out = copy.deepcopy(base)
    for k, v in keys.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = overlay(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def rooted_worlds(keys, folder):
    """keys with each world YAML of study.environments made absolute against
    `folder` (the variants file's): the written config lives elsewhere, and a
    study reads a relative world path against its own config's folder."""
    envs = keys.get("study", {}).get("environments") if isinstance(keys.get("study"), dict) else None
    if not isinstance(envs, list):
        return keys
    out = copy.deepcopy(keys)
    out["study"]["environments"] = [
        os.path.normpath(os.path.join(folder, e)) if isinstance(e, str) and e.endswith((".yaml", ".yml")) else e
        for e in envs]
    return out


def load_variants(path, seeds=None):
    """[(name, config dict)] in file order; errors name the file and the key."""
    with open(path) as f:
        spec = yaml.safe_load(f)
    if not isinstance(spec, dict) or not isinstance(spec.get("variants"), dict) or "base" not in spec:
        raise ValueError(f"{path}: expected a map with 'base' and 'variants'")
    base_path = os.path.join(os.path.dirname(os.path.abspath(path)), spec["base"])
    with open(base_path) as f:
        base = yaml.safe_load(f)
    n = seeds if seeds is not None else spec.get("seeds")
    if n is not None and (not isinstance(n, int) or isinstance(n, bool) or n < 1):
        raise ValueError(f"{path}: seeds: expected a whole number >= 1, got {n!r}")
    out = []
    for name, keys in spec["variants"].items():
        if not isinstance(name, str) or not NAME.match(name):
            raise ValueError(f"{path}: variants: bad name {name!r} (letters, digits, _ . + - only)")
        if keys is None:
            keys = {}
        if not isinstance(keys, dict):
            raise ValueError(f"{path}: variants.{name}: expected a map of config keys")
        config = overlay(base, rooted_worlds(keys, os.path.dirname(os.path.abspath(path))))
        if n is not None:
            config.setdefault("study", {})["seeds"] = n
        out.append((name, config))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("variants")
    ap.add_argument("out")
    ap.add_argument("--seeds", type=int)
    ap.add_argument("--only", nargs="+", default=None)
    ap.add_argument("--cli", default=os.path.join(HERE, "..", "build", "src", "coexplore", "cli", "coexplore"))
    ap.add_argument("--jobs", type=int, default=None)
    a = ap.parse_args()
    try:
        variants = load_variants(a.variants, a.seeds)
    except (OSError, ValueError, yaml.YAMLError) as e:
        sys.exit(f"ablation.py: {e}")
    names = [n for n, _ in variants]
    for n in a.only or []:
        if n not in names:
            sys.exit(f"ablation.py: --only: unknown variant '{n}' (have: {', '.join(names)})")
    if not os.access(a.cli, os.X_OK):
        sys.exit(f"ablation.py: {a.cli} is not built (bash scripts/main.sh first)")
    for name, config in variants:
        if a.only and name not in a.only:
            continue
        folder = os.path.join(a.out, name)
        os.makedirs(folder, exist_ok=True)
        tmp = os.path.join(folder, "config.yaml.tmp")
        with open(tmp, "w") as f:
            yaml.safe_dump(config, f, sort_keys=False)
        os.replace(tmp, os.path.join(folder, "config.yaml"))
        print(f"ablation: {name} -> {folder}", flush=True)
        cmd = [a.cli, "study", "--config", os.path.join(folder, "config.yaml"), "--out", os.path.join(folder, "study")]
        if a.jobs:
            cmd += ["--jobs", str(a.jobs)]
        if subprocess.run(cmd).returncode != 0:
            sys.exit(f"ablation.py: the study of variant '{name}' failed")
    done = [n for n in names if os.path.exists(os.path.join(a.out, n, "study", "report.md"))]
    subprocess.run([sys.executable, os.path.join(HERE, "ablation_summary.py"), a.out, *done], check=True)


if __name__ == "__main__":
    main()
