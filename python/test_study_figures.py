#!/usr/bin/python3
"""Tests of study_figures.py: each environment's entropy figure gets the file
name report.md links (src/coexplore/experiments/report.cc), never one with ':'."""
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import study_figures  # noqa: E402


class EntropyFigureNames(unittest.TestCase):
    def test_a_seeded_cave_gets_a_file_name_without_a_colon(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "curves.csv"), "w") as f:
                f.write("env,objective,t,roi_mean,roi_std,map_mean,map_std\n")
                for env in ("cave:7", "room_small_two_walls"):
                    for t in range(3):
                        f.write(f"{env},oavi,{t},{10 - t},1,{100 - t},2\n")
            study_figures.entropy_figures(d, study_figures.read_curves(d))
            names = sorted(n for n in os.listdir(d) if n.endswith(".png"))
            self.assertEqual(names, ["fig_entropy_cave_7.png", "fig_entropy_room_small_two_walls.png"])


if __name__ == "__main__":
    unittest.main()
