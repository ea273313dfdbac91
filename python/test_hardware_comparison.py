#!/usr/bin/python3
"""Tests of hardware_comparison.py on synthetic arena curves whose verdicts are known."""
import csv
import json
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hardware_comparison as hc  # noqa: E402


def write_curves(folder, roi, mp, std=0.0):
    """curves.csv of an arena study from {objective: f(t)} for ROI and map entropy
    (the spread over seeds `std` at every t > 0)."""
    with open(os.path.join(folder, "curves.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["env", "objective", "t", "roi_mean", "roi_std", "map_mean", "map_std"])
        for o in hc.OBJECTIVES:
            for t in range(121):
                spread = std if t > 0 else 0.0
                w.writerow(["arena", o, t, roi[o](t), spread, mp[o](t), spread])


def ramp(h0, h1, t1):
    """h0 falling linearly to h1 at t1, flat after."""
    return lambda t: h0 + (h1 - h0) * min(t, t1) / t1


class HardwareComparisonTest(unittest.TestCase):
    def verdicts(self, roi, mp, std=0.0, seeds=1):
        with tempfile.TemporaryDirectory() as d:
            write_curves(d, roi, mp, std)
            groups = [{"env": "arena", "objective": o, "trials": seeds} for o in hc.OBJECTIVES]
            with open(os.path.join(d, "summary.json"), "w") as f:
                json.dump({"groups": groups}, f)
            self.assertTrue(hc.write(d))
            self.assertTrue(os.path.exists(os.path.join(d, "fig_hardware_overlay.png")))
            with open(os.path.join(d, "hardware_comparison.md")) as f:
                text = f.read()
        rows = [line for line in text.splitlines() if line.startswith("| ") and "---" not in line][1:]
        return [row.split(" | ")[3] for row in rows]

    def test_curves_shaped_like_the_claims_reproduce_them(self):
        # ROI reductions at 20 s: ROI-CSQMI 60%, OAVI 30% (2x), CSQMI 15% (4x);
        # map reductions at 99 s: CSQMI 60%, OAVI 52.5% = 1.75 x ROI-CSQMI's 30%,
        # which is flat after 50 s.
        roi = {"roi_csqmi": ramp(1000, 400, 12), "oavi": ramp(1000, 400, 40), "csqmi": ramp(1000, 400, 80)}
        mp = {"csqmi": ramp(1000, 400, 99), "oavi": ramp(1000, 475, 99), "roi_csqmi": ramp(1000, 700, 40)}
        self.assertEqual(self.verdicts(roi, mp), ["**reproduced**"] * 4)

    def test_orders_within_two_standard_errors_are_not_distinguished(self):
        # The same curves with a spread over 4 seeds of 300 bits (standard error
        # 150 bits, 15% of H(0)): no order survives, and the verdicts say so.
        roi = {"roi_csqmi": ramp(1000, 400, 12), "oavi": ramp(1000, 400, 40), "csqmi": ramp(1000, 400, 80)}
        mp = {"csqmi": ramp(1000, 400, 99), "oavi": ramp(1000, 475, 99), "roi_csqmi": ramp(1000, 700, 40)}
        self.assertEqual(self.verdicts(roi, mp, std=300.0, seeds=4), [hc.TIE] * 4)

    def test_too_small_a_lead_is_direction_only(self):
        # ROI-CSQMI 60% against OAVI 50% (1.2x) and CSQMI 40% (1.5x) at 20 s.
        roi = {"roi_csqmi": ramp(1000, 400, 12), "oavi": ramp(1000, 400, 24), "csqmi": ramp(1000, 400, 30)}
        mp = {"csqmi": ramp(1000, 400, 99), "oavi": ramp(1000, 475, 99), "roi_csqmi": ramp(1000, 700, 40)}
        self.assertEqual(self.verdicts(roi, mp)[1], "**direction reproduced, size not**")

    def test_reversed_curves_do_not_reproduce_them(self):
        roi = {"roi_csqmi": ramp(1000, 400, 48), "oavi": ramp(1000, 400, 30), "csqmi": ramp(1000, 400, 12)}
        mp = {"csqmi": ramp(1000, 700, 40), "oavi": ramp(1000, 900, 99), "roi_csqmi": ramp(1000, 400, 99)}
        self.assertEqual(self.verdicts(roi, mp), ["not reproduced"] * 4)

    def test_the_papers_own_curves_give_the_documented_measures(self):
        roi = hc.read_paper("hardware_roi_entropy.csv")
        mp = hc.read_paper("hardware_map_entropy.csv")
        m = hc.claims(roi, mp)
        self.assertAlmostEqual(m["roi"]["roi_csqmi"][0] / m["roi"]["oavi"][0], 2.70, delta=0.01)
        self.assertAlmostEqual(m["roi"]["roi_csqmi"][0] / m["roi"]["csqmi"][0], 3.33, delta=0.01)
        self.assertAlmostEqual(m["map"]["oavi"][0] / m["map"]["roi_csqmi"][0] - 1.0, 0.88, delta=0.01)

    def test_size_bands_are_half_to_twice_the_stated_excess(self):
        # The same rule as report.md's (claims.h: ratio_band, excess_band).
        self.assertEqual(hc.ROI_VS_OAVI, (1.5, 3.0))
        self.assertEqual(hc.ROI_VS_CSQMI, (2.5, 7.0))
        self.assertEqual(hc.MAP_EXCESS, (0.375, 1.5))

    def test_a_size_on_a_band_edge_is_reproduced(self):
        # H(0) = 1024 bits, so every ratio below is exact. ROI reductions at
        # 20 s: ROI-CSQMI 75%, OAVI 50% (1.5x, the lower edge), CSQMI 25% (3x);
        # map reductions at 99 s: ROI-CSQMI 25%, OAVI 34.375% (+37.5%, the
        # lower edge).
        roi = {"roi_csqmi": ramp(1024, 256, 12), "oavi": ramp(1024, 512, 20), "csqmi": ramp(1024, 768, 20)}
        mp = {"csqmi": ramp(1024, 256, 99), "oavi": ramp(1024, 672, 99), "roi_csqmi": ramp(1024, 768, 40)}
        self.assertEqual(self.verdicts(roi, mp)[1:3], ["**reproduced**"] * 2)
        # Just past the edges (OAVI's ROI reduction 50.8%: 1.48x; its map
        # reduction 34.2%: +36.7%) the sizes are missed.
        roi["oavi"] = ramp(1024, 504, 20)
        mp["oavi"] = ramp(1024, 674, 99)
        self.assertEqual(self.verdicts(roi, mp)[1:3], ["**direction reproduced, size not**"] * 2)

    def test_a_study_without_every_objective_is_skipped(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "curves.csv"), "w") as f:
                f.write("env,objective,t,roi_mean,roi_std,map_mean,map_std\narena,csqmi,0,1,0,1,0\n")
            self.assertFalse(hc.write(d))
            self.assertFalse(os.path.exists(os.path.join(d, "hardware_comparison.md")))


if __name__ == "__main__":
    unittest.main()
