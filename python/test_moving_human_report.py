#!/usr/bin/python3
"""Tests of moving_human_report.py on a synthetic study folder."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import moving_human_report  # noqa: E402


def view(t, hidden, seen, half):
    return {"t": t, "x": 0, "y": 0, "z": 1.7, "yaw": 0, "roi_marked": 10, "hidden_new_cells": hidden,
            "seen_by_later_views": seen, "half_time_s": half, "robot_observed_fraction": 1.0, "fov_xy": []}


def write_trial(study, env, objective, seed, half, in_view, first_roi):
    d = os.path.join(study, "trials", env, objective, f"seed_{seed}")
    os.makedirs(d)
    views = [view(0, 5000, 0, 20), view(30, 400, 100, half), view(60, 120, 50, 5)]  # the last: 70 left, not counted
    s = {"env": env, "objective": objective, "seed": seed, "human_views": views, "new_roi_views": 1,
         "new_roi_halved": 1 if half >= 0 else 0, "time_in_latest_view_fraction": in_view,
         "robot_observations_in_latest_view_fraction": in_view / 2, "first_view_roi_entropy_bits": first_roi,
         "roi_entropy_final": 9000.0, "map_entropy_final": 100000.0}
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(s, f)


class MovingHumanReportTest(unittest.TestCase):
    def test_groups_are_averaged_beside_the_single_view(self):
        with tempfile.TemporaryDirectory() as d:
            write_trial(d, "room", "oavi", 0, 10.0, 0.2, 2000.0)
            write_trial(d, "room", "oavi", 1, 30.0, 0.4, 2200.0)
            write_trial(d, "room", "csqmi", 0, -1.0, 0.0, 2500.0)
            single = os.path.join(d, "single.csv")
            with open(single, "w") as f:
                f.write("env,objective,seed,roi_entropy_final,map_entropy_final\n"
                        "room,oavi,0,1900,90000\nroom,oavi,1,2100,110000\nroom,csqmi,0,2400,95000\n")
            subprocess.run([sys.executable, os.path.join(HERE, "moving_human_report.py"), d, single], check=True,
                           capture_output=True)
            with open(os.path.join(d, "moving_human.md")) as f:
                text = f.read()
            # CSQMI first (the fixed order), then OAVI: 1 view each, halved in 1 of 2 / 2 of 2.
            self.assertIn("| room | CSQMI | 1.0 | 0% | - | 0.0% | 0.0% | 2500 | 2400 | 9000 | 100000 | 95000 |", text)
            self.assertIn("| room | OAVI | 1.0 | 100% | 20.0 | 30.0% | 15.0% | 2100 | 2000 | 9000 | 100000 | 100000 |",
                          text)
            self.assertIn("| all | OAVI |", text)
            self.assertIn("3 views per trial (every 30 s)", text)

    def test_a_single_view_study_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "trials", "room", "oavi", "seed_0"))
            with open(os.path.join(d, "trials", "room", "oavi", "seed_0", "summary.json"), "w") as f:
                json.dump({"env": "room"}, f)
            r = subprocess.run([sys.executable, os.path.join(HERE, "moving_human_report.py"), d, "x.csv"],
                               capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("not a moving-human trial", r.stderr)

    def test_mean_skips_missing_values(self):
        self.assertEqual(moving_human_report.mean([1.0, None, 3.0]), 2.0)
        self.assertIsNone(moving_human_report.mean([None]))


if __name__ == "__main__":
    unittest.main()
