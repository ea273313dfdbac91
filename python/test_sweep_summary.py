#!/usr/bin/python3
"""Tests of sweep_summary.py on synthetic study reports."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import sweep_summary  # noqa: E402

REPORT = """# coexplore study report

## The paper's claims beside ours

| claim | paper | ours | verdict | rule |
|---|---|---|---|---|
| first claim | 3x | {a} | **reproduced** | rule one |
| second claim |  | {b} | not reproduced | rule two |

## Per environment

| objective | trials |
|---|---|
| csqmi | 1 |
"""


class SweepSummaryTest(unittest.TestCase):
    def test_claims_are_read_from_the_first_table_only(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "report.md")
            with open(path, "w") as f:
                f.write(REPORT.format(a="2.5x", b="0.1"))
            self.assertEqual(sweep_summary.claims(path),
                             [("first claim", "2.5x", "**reproduced**"), ("second claim", "0.1", "not reproduced")])

    def test_summary_has_one_column_per_duration(self):
        with tempfile.TemporaryDirectory() as d:
            for t, a in (("1", "1.1x"), ("4", "4.4x")):
                os.makedirs(os.path.join(d, f"T{t}", "study"))
                with open(os.path.join(d, f"T{t}", "study", "report.md"), "w") as f:
                    f.write(REPORT.format(a=a, b="0"))
            subprocess.run([sys.executable, os.path.join(HERE, "sweep_summary.py"), d, "1", "4"], check=True)
            with open(os.path.join(d, "summary.md")) as f:
                text = f.read()
            self.assertIn("| claim | T = 1 s | T = 4 s |", text)
            self.assertIn("| first claim | **reproduced**: 1.1x | **reproduced**: 4.4x |", text)

    def test_a_missing_study_is_named(self):
        with tempfile.TemporaryDirectory() as d:
            r = subprocess.run([sys.executable, os.path.join(HERE, "sweep_summary.py"), d, "3"],
                               capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("T3", r.stderr)


if __name__ == "__main__":
    unittest.main()
