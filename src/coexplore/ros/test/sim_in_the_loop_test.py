#!/usr/bin/python3
"""The simulator in the loop (ctest ros_sim_in_the_loop).

Starts its own ROS master on a free loopback port (so parallel ctest runs never
share one), launches coexplore_node and coexplore_sim_node with launch/sim.launch
for 30 simulated seconds in two_walls with OAVI, and checks that the robot
moves, ROI entropy falls and nothing collides. Then it runs `coexplore trial`
with the same seed, duration and settings (config/sim.yaml as a study config)
and compares: the same position at every step and the same entropies each
second, within the stated tolerances. Every wait is bounded; the master and the
nodes are killed whatever happens.
"""
import argparse
import csv
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import time

import yaml

from ros_processes import kill, ros_env, start_master, stop_on_signals

# The nodes decode the simulator's images as the engine reads its own frames,
# but the trial hands the engine world-frame points without an image: the two
# round differently (float32 z-depth back-projected through a quaternion pose
# versus origin + direction * range), so a few cells per frame see a ray end in
# the neighbouring cell. The chosen primitives stay the same, so positions
# agree to rounding; the entropies within a small fraction.
POSITION_TOLERANCE_M = 1e-4
ENTROPY_RELATIVE_TOLERANCE = 5e-3


def read_ply(path):
    with open(path, "rb") as f:
        data = f.read()
    head_end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:head_end].decode()
    if "binary_little_endian" not in header:
        raise ValueError(f"{path}: not a binary little-endian PLY")
    n = next(int(line.split()[2]) for line in header.splitlines() if line.startswith("element vertex"))
    body = data[head_end:]
    if len(body) < 12 * n:
        raise ValueError(f"{path}: {n} vertices need {12 * n} bytes, it holds {len(body)}")
    return [struct.unpack_from("<3f", body, 12 * i) for i in range(n)]


def read_series(path):
    with open(path) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def study_config(sim_yaml, out):
    """config/sim.yaml as `coexplore trial --config`: the world's box, the exact image path."""
    with open(sim_yaml) as f:
        doc = yaml.safe_load(f)
    resolution = doc.pop("grid")["resolution"]
    doc["preset"] = "paper_sim"
    doc["trial"] = {"resolution": resolution, "robot_extra_downsample": 1}
    with open(out, "w") as f:
        yaml.safe_dump(doc, f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--package-path", required=True, help="the folder holding the coexplore ROS package")
    ap.add_argument("--cli", required=True, help="the coexplore command")
    ap.add_argument("--work", required=True)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--timeout", type=float, default=600.0, help="wall seconds the launch may take")
    a = ap.parse_args()

    work = os.path.abspath(a.work)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    env = ros_env(work, a.package_path)
    ros_out = os.path.join(work, "ros")
    failures = []

    def check(ok, what):
        print(("ok    " if ok else "FAIL  ") + what)
        if not ok:
            failures.append(what)

    master = launch = None
    with open(os.path.join(work, "master.log"), "w") as mlog, open(os.path.join(work, "launch.log"), "w") as llog:
        try:
            master = start_master(env, mlog)
            start = time.monotonic()
            launch = subprocess.Popen(
                ["roslaunch", "coexplore", "sim.launch", "world:=two_walls", "objective:=oavi",
                 f"seed:={a.seed}", f"duration:={a.duration}", f"output_dir:={ros_out}"],
                env=env, stdout=llog, stderr=subprocess.STDOUT, start_new_session=True, cwd=work)
            try:
                launch.wait(timeout=a.timeout)
            except subprocess.TimeoutExpired:
                failures.append(f"the launch did not finish in {a.timeout:.0f} s")
            print(f"ros run: {time.monotonic() - start:.1f} s wall")
        finally:
            kill(launch, "roslaunch")
            kill(master, "rosmaster")
    if failures:
        print(open(os.path.join(work, "launch.log")).read()[-4000:])
        print("\n".join("FAIL  " + f for f in failures))
        return 1

    summary_path = os.path.join(ros_out, "summary.json")
    if not os.path.exists(summary_path):
        print(open(os.path.join(work, "launch.log")).read()[-4000:])
        print(f"FAIL  the simulator wrote no {summary_path}")
        return 1
    ros = json.load(open(summary_path))
    live = ros.get("live", {})
    steps = int(round(a.duration * 10))
    check(ros["collisions"] == 0, f"no collisions ({ros['collisions']})")
    check(ros["distance_m"] > 1.0, f"the robot moved ({ros['distance_m']:.2f} m)")
    check(ros["roi_entropy_final"] < ros["roi_entropy_initial"],
          f"ROI entropy fell ({ros['roi_entropy_initial']:.0f} -> {ros['roi_entropy_final']:.0f} bits)")
    check(live.get("robot_fused") == steps, f"every robot frame fused ({live.get('robot_fused')} of {steps})")
    for key in ("robot_dropped_no_pose", "human_dropped_no_pose", "plans_on_stale_map", "rejected", "bad_messages"):
        check(live.get(key) == 0, f"{key} = {live.get(key)}")
    saved = os.path.join(ros_out, "map")
    check(all(os.path.exists(os.path.join(saved, f)) for f in ("map.bt", "cells.ply", "stats.json")),
          "save_map wrote map.bt, cells.ply and stats.json")

    # The same trial through `coexplore trial`.
    study = os.path.join(work, "study.yaml")
    study_config(os.path.join(a.package_path, "coexplore", "config", "sim.yaml"), study)
    trial_dir = os.path.join(work, "trial")
    subprocess.run([a.cli, "trial", "--env", "two_walls", "--objective", "oavi", "--seed", str(a.seed),
                    "--duration", str(a.duration), "--config", study, "--out", trial_dir],
                   check=True, timeout=a.timeout, stdout=subprocess.DEVNULL)
    trial = json.load(open(os.path.join(trial_dir, "summary.json")))
    check(trial["collisions"] == ros["collisions"], "the trial's collisions too")
    p_ros, p_trial = read_ply(os.path.join(ros_out, "trajectory.ply")), read_ply(os.path.join(trial_dir, "trajectory.ply"))
    check(len(p_ros) == len(p_trial), f"one position per step ({len(p_ros)} and {len(p_trial)})")
    worst = max(math.dist(p, q) for p, q in zip(p_ros, p_trial))
    check(worst <= POSITION_TOLERANCE_M, f"positions equal the trial's: max difference {worst:.3g} m")
    s_ros, s_trial = read_series(os.path.join(ros_out, "timeseries.csv")), read_series(os.path.join(trial_dir, "timeseries.csv"))
    check(len(s_ros) == len(s_trial), f"one time-series row per second ({len(s_ros)} and {len(s_trial)})")
    for key in ("roi_entropy", "map_entropy"):
        rel = max(abs(r[key] - t[key]) / max(abs(t[key]), 1.0) for r, t in zip(s_ros, s_trial))
        check(rel <= ENTROPY_RELATIVE_TOLERANCE, f"{key} equals the trial's: max relative difference {rel:.3g}")
    with open(os.path.join(saved, "stats.json")) as f:
        saved_stats = json.load(f)
    rel = abs(saved_stats["roi_entropy_bits"] - trial["roi_entropy_final"]) / trial["roi_entropy_final"]
    check(rel <= ENTROPY_RELATIVE_TOLERANCE, f"the saved map's ROI entropy equals the trial's final (relative {rel:.3g})")
    print(f"{len(failures)} failed" if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    stop_on_signals()
    sys.exit(main())
