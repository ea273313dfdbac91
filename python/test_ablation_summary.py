#!/usr/bin/python3
"""Tests of ablation.py (variants laid over a base) and ablation_summary.py (the table)."""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import ablation  # noqa: E402
import ablation_summary  # noqa: E402

REPORT = """# coexplore study report

## The paper's claims beside ours

| claim | paper | ours | verdict | rule |
|---|---|---|---|---|
| first claim | 3x | {a} | **{va}** | r1 |
| second claim |  | {b} | **{vb}** | r2 |

| claim | paper | ours | verdict | rule |
|---|---|---|---|---|
| a later table | | x | **reproduced** | r9 |
"""

TRIALS = ("env,objective,seed,duration_s,collisions,roi_entropy_initial,roi_entropy_final,map_entropy_initial,"
          "map_entropy_final,plan_ms_mean,plan_ms_std,distance_m,time_in_roi_fraction,roi_half_time_s,"
          "early_occluded_distance_m,fallbacks,wall_s\n")


def write_study(root, name, a, va, b, vb, rows):
    study = os.path.join(root, name, "study")
    os.makedirs(study)
    with open(os.path.join(study, "report.md"), "w") as f:
        f.write(REPORT.format(a=a, va=va, b=b, vb=vb))
    with open(os.path.join(study, "trials.csv"), "w") as f:
        f.write(TRIALS)
        for obj, collisions, fallbacks in rows:
            f.write(f"e,{obj},0,600,{collisions},1,1,1,1,1,0,1,0,-1,1,{fallbacks},1\n")


class OverlayTest(unittest.TestCase):
    def test_maps_merge_and_other_values_replace(self):
        base = {"a": {"x": 1, "y": [1, 2]}, "b": 2}
        got = ablation.overlay(base, {"a": {"y": [3], "z": 4}, "c": {"d": 5}})
        self.assertEqual(got, {"a": {"x": 1, "y": [3], "z": 4}, "b": 2, "c": {"d": 5}})
        self.assertEqual(base, {"a": {"x": 1, "y": [1, 2]}, "b": 2}, "the base is not modified")

    def test_the_shipped_variants_load_and_each_changes_the_base_but_baseline(self):
        path = os.path.join(HERE, "..", "configs", "ablation", "variants.yaml")
        variants = dict(ablation.load_variants(path))
        self.assertIn("baseline", variants)
        self.assertIn("fallback_argmax", variants)
        base = variants["baseline"]
        self.assertEqual(base["study"]["seeds"], 10)
        for name, config in variants.items():
            if name != "baseline":
                self.assertNotEqual(config, base, name)
        self.assertEqual(variants["fallback_argmax"]["planning"]["when_uninformative"], "argmax")
        self.assertEqual(variants["fallback_argmax"]["planning"]["planning_rate_hz"], 1.0, "merged, not replaced")

    def test_world_yamls_of_a_variant_are_read_against_the_variants_file(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "base.yaml"), "w") as f:
                f.write("study: {seeds: 30, environments: [single_wall]}\n")
            with open(os.path.join(d, "variants.yaml"), "w") as f:
                f.write("base: base.yaml\nvariants:\n  mine: {study: {environments: [w/a.yaml, cave]}}\n")
            envs = dict(ablation.load_variants(os.path.join(d, "variants.yaml")))["mine"]["study"]["environments"]
            self.assertEqual(envs, [os.path.join(d, "w", "a.yaml"), "cave"], "a built-in name stays a name")
        keys = {"study": {"environments": ["w/a.yaml", "single_wall"], "seeds": 2}}
        self.assertEqual(ablation.rooted_worlds(keys, "/x")["study"],
                         {"environments": ["/x/w/a.yaml", "single_wall"], "seeds": 2})
        self.assertEqual(keys["study"]["environments"][0], "w/a.yaml", "the keys are not modified")

    def test_the_small_rooms_variant_uses_the_built_in_small_rooms(self):
        path = os.path.join(HERE, "..", "configs", "ablation", "variants.yaml")
        envs = dict(ablation.load_variants(path))["small_rooms"]["study"]["environments"]
        self.assertEqual(envs, ["room_small_single_wall", "room_small_two_walls", "room_small_multiple_obstacles",
                                "cave"])

    def test_bad_names_and_seeds_are_refused_naming_the_file(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "base.yaml"), "w") as f:
                f.write("study: {seeds: 30}\n")
            spec = os.path.join(d, "v.yaml")
            for text, message in (("base: base.yaml\nvariants: {'a/b': {}}\n", "bad name"),
                                  ("base: base.yaml\nseeds: 0\nvariants: {a: {}}\n", "seeds"),
                                  ("base: base.yaml\nvariants: {a: 3}\n", "variants.a"),
                                  ("variants: {a: {}}\n", "expected a map")):
                with open(spec, "w") as f:
                    f.write(text)
                with self.assertRaises(ValueError) as e:
                    ablation.load_variants(spec)
                self.assertIn(spec, str(e.exception))
                self.assertIn(message, str(e.exception))


class SummaryTest(unittest.TestCase):
    def test_counts_verdicts_collisions_and_fallbacks(self):
        with tempfile.TemporaryDirectory() as d:
            write_study(d, "baseline", "6.1x", "direction reproduced, size not", "0.4", "reproduced",
                        [("csqmi", 0, 10), ("csqmi", 0, 20), ("roi_csqmi", 0, 300)])
            write_study(d, "argmax", "3.0x", "reproduced", "0.1", "not reproduced",
                        [("csqmi", 2, 0), ("roi_csqmi", 1, 0)])
            subprocess.run([sys.executable, os.path.join(HERE, "ablation_summary.py"), d, "baseline", "argmax"],
                           check=True)
            with open(os.path.join(d, "summary.md")) as f:
                md = f.read()
            self.assertIn("| baseline | 3 | 1 | 1 | dir: 6.1x | yes: 0.4 | 0 | 15 | 300 |", md)
            self.assertIn("| argmax | 2 | 1 | 0 | yes: 3.0x | no: 0.1 | 3 | 0 | 0 |", md)
            self.assertIn("- C2: second claim", md)
            self.assertNotIn("a later table", md)
            with open(os.path.join(d, "summary.csv"), newline="") as f:
                rows = list(csv.DictReader(f))
            self.assertEqual([r["variant"] for r in rows], ["baseline", "argmax"])
            self.assertEqual(rows[1]["C1_verdict"], "reproduced")
            self.assertEqual(rows[0]["fallbacks_roi_csqmi"], "300.0")
            with open(os.path.join(d, "summary.png"), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_a_missing_study_is_an_error_naming_it(self):
        with tempfile.TemporaryDirectory() as d:
            r = subprocess.run([sys.executable, os.path.join(HERE, "ablation_summary.py"), d, "nothere"],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 1)
            self.assertIn("nothere", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "summary.md")))


if __name__ == "__main__":
    unittest.main()
