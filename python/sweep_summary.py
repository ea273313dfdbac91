#!/usr/bin/python3
"""The paper's claims across the studies of a primitive-duration sweep.

  sweep_summary.py OUT T [T ...]

Reads OUT/T<T>/study/report.md (the claims table the study writes) for every T
and writes OUT/summary.md: one row per claim, our measure and verdict per T.
"""
import os
import sys


def claims(report):
    """[(claim, ours, verdict)] from the first table of a study report."""
    rows, inside = [], False
    with open(report) as f:
        for line in f:
            if line.startswith("| claim |"):
                inside = True
                continue
            if inside:
                if not line.startswith("|"):
                    break
                cells = [c.strip() for c in line.strip().strip("|").split("|")]
                if cells[0].startswith("---"):
                    continue
                rows.append((cells[0], cells[2], cells[3]))
    return rows


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: sweep_summary.py OUT T [T ...]")
    out, durations = sys.argv[1], sys.argv[2:]
    tables = {}
    for t in durations:
        report = os.path.join(out, f"T{t}", "study", "report.md")
        if not os.path.exists(report):
            sys.exit(f"sweep_summary.py: {report} is missing (has the study for T = {t} s run?)")
        tables[t] = claims(report)
    names = [c for c, _, _ in tables[durations[0]]]
    lines = ["# The paper's claims against the primitive duration T", "",
             "Each column is the paper's study (configs/paper_sim.yaml) with the primitives held for T "
             "seconds; the study and planning rates are unchanged. Verdicts and rules as in each study's "
             "report.md.", "",
             "| claim | " + " | ".join(f"T = {t} s" for t in durations) + " |",
             "|---|" + "---|" * len(durations)]
    for i, name in enumerate(names):
        cells = []
        for t in durations:
            _, ours, verdict = tables[t][i]
            cells.append(f"{verdict}: {ours}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    tmp = os.path.join(out, "summary.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, os.path.join(out, "summary.md"))


if __name__ == "__main__":
    main()
