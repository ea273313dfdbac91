#!/usr/bin/python3
"""The paper's hardware experiment beside a study of the simulated arena.

  fig_hardware_overlay.png  ROI and map entropy over time, each divided by its
                            value at t = 0, the paper's hardware curves (dashed,
                            data/paper/) beside ours (solid, mean over seeds)
  hardware_comparison.md    the paper's hardware claims, the same measure on
                            the paper's plotted data and on ours, and a verdict

Entropies are compared relative to their start: the paper's arena map and ROI
hold other cell counts than ours (its grid and room are not given exactly).
Run as hardware_comparison.py STUDY_DIR (a study with the "arena" environment,
e.g. configs/paper_hw.yaml); study_figures.py calls it for such a study.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

OBJECTIVES = ("csqmi", "roi_csqmi", "oavi")
COLORS = {"csqmi": (0.8, 0.31, 0.11), "roi_csqmi": (0.0, 0.17, 1.0), "oavi": (0.25, 0.5, 0.3)}
LABELS = {"csqmi": "CSQMI", "roi_csqmi": "ROI-CSQMI", "oavi": "OAVI"}
PAPER_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "paper")
WINDOW_S = 99.0  # the paper plots its hardware runs over 0..99 s
# "Explores the ROI twice as fast": reductions compared at 20 s, when the paper's
# ROI-CSQMI has done most of its ROI (on its data: 2.7x OAVI's, 3.3x CSQMI's).
# A time to halve the ROI entropy would not do: clamped free cells keep
# H(0.12) = 0.53 bits, so our fully seen ROI stays near half its start.
ROI_TIME_S = 20.0


def read_paper(name):
    """{objective: [(t, H)]} from a data/paper CSV (blank field: no point)."""
    with open(os.path.join(PAPER_DIR, name)) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header = rows[0]
    out = {h: [] for h in header[1:]}
    for r in rows[1:]:
        for h, v in zip(header[1:], r[1:]):
            if v:
                out[h].append((float(r[0]), float(v)))
    return out


def read_ours(study, env="arena"):
    """({objective: [(t, ROI H)]}, {objective: [(t, map H)]}), means over seeds."""
    roi, mp = {}, {}
    with open(os.path.join(study, "curves.csv")) as f:
        for row in csv.DictReader(f):
            if row["env"] != env:
                continue
            t = float(row["t"])
            roi.setdefault(row["objective"], []).append((t, float(row["roi_mean"])))
            mp.setdefault(row["objective"], []).append((t, float(row["map_mean"])))
    return roi, mp


def at(series, t):
    """The last value at or before t."""
    value = series[0][1]
    for tt, h in series:
        if tt > t:
            break
        value = h
    return value


def reduction(series, t):
    """(H(0) - H(t)) / H(0)."""
    return (series[0][1] - at(series, t)) / series[0][1]


def claims(roi, mp):
    """The measures behind the claims for one data set: relative map reduction
    at the window's end, relative ROI reduction at ROI_TIME_S, relative map
    reduction after 50 s."""
    out = {}
    red = {o: reduction(mp[o], WINDOW_S) for o in OBJECTIVES}
    out["map"] = red
    out["roi"] = {o: reduction(roi[o], ROI_TIME_S) for o in OBJECTIVES}
    out["after50"] = {o: (at(mp[o], 50.0) - at(mp[o], WINDOW_S)) / mp[o][0][1] for o in OBJECTIVES}
    return out


def verdicts(paper, ours):
    rows = []
    # 1. CSQMI reduces the total map entropy fastest.
    def map_text(d):
        return ", ".join(f"{LABELS[o]} {100 * d['map'][o]:.0f}%" for o in OBJECTIVES)
    best = max(OBJECTIVES, key=lambda o: ours["map"][o])
    rows.append(("CSQMI reduces the total uncertainty fastest", map_text(paper), map_text(ours),
                 "**reproduced**" if best == "csqmi" else "not reproduced",
                 f"map entropy reduction at {WINDOW_S:.0f} s relative to H(0): CSQMI largest"))
    # 2. ROI-CSQMI explores the ROI 2x as fast as OAVI and 4x as fast as CSQMI.
    def roi_text(d):
        r = d["roi"]
        tail = ""
        if r["oavi"] > 0 and r["csqmi"] > 0:
            tail = f" (ROI-CSQMI {r['roi_csqmi'] / r['oavi']:.1f}x OAVI's, {r['roi_csqmi'] / r['csqmi']:.1f}x CSQMI's)"
        return ", ".join(f"{LABELS[o]} {100 * r[o]:.0f}%" for o in OBJECTIVES) + tail
    r = ours["roi"]
    largest = all(r["roi_csqmi"] > r[o] for o in ("csqmi", "oavi"))
    size = largest and r["oavi"] > 0 and r["csqmi"] > 0 and 1.0 <= r["roi_csqmi"] / r["oavi"] <= 4.0 and \
        2.0 <= r["roi_csqmi"] / r["csqmi"] <= 8.0
    rows.append(("ROI-CSQMI explores the ROI twice as fast as OAVI and 4x as fast as CSQMI",
                 roi_text(paper), roi_text(ours),
                 "**reproduced**" if size else "**direction reproduced, size not**" if largest else "not reproduced",
                 f"ROI entropy reduction at {ROI_TIME_S:.0f} s relative to H(0); reproduced if ROI-CSQMI's is largest "
                 "and 1-4x OAVI's, 2-8x CSQMI's (half to twice the stated 2x and 4x), direction if largest"))
    # 3. OAVI reduces the map entropy 75% more than ROI-CSQMI.
    def plus(d):
        return d["map"]["oavi"] / d["map"]["roi_csqmi"] - 1.0 if d["map"]["roi_csqmi"] > 0 else float("inf")
    p = plus(ours)
    rows.append(("OAVI reduces the map entropy 75% more than ROI-CSQMI",
                 f"+{100 * plus(paper):.0f}% (text: +75%)", f"{100 * p:+.0f}%",
                 "**reproduced**" if 0.375 <= p <= 1.5 else "**direction reproduced, size not**" if p > 0
                 else "not reproduced",
                 f"reduction OAVI / reduction ROI-CSQMI - 1 at {WINDOW_S:.0f} s; reproduced if in "
                 "[+37%, +150%] (half to twice 75%), direction if > 0"))
    # 4. ROI-CSQMI stops exploring once it reaches the ROI (the plateau after 50 s).
    def after_text(d):
        return ", ".join(f"{LABELS[o]} {100 * d['after50'][o]:.1f}%" for o in OBJECTIVES)
    least = min(OBJECTIVES, key=lambda o: ours["after50"][o])
    rows.append(("ROI-CSQMI plateaus: no actions outside the ROI once it is reached", after_text(paper),
                 after_text(ours), "**reproduced**" if least == "roi_csqmi" else "not reproduced",
                 f"map entropy reduced between 50 s and {WINDOW_S:.0f} s, relative to H(0): ROI-CSQMI smallest"))
    return rows


def overlay_figure(study, paper_roi, paper_map, roi, mp):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, paper, ours, name in ((axes[0], paper_roi, roi, "ROI"), (axes[1], paper_map, mp, "map")):
        for o in OBJECTIVES:
            for series, style, who in ((paper[o], "--", "paper (hardware)"), (ours[o], "-", "ours (simulated arena)")):
                h0 = series[0][1]
                ax.plot([t for t, _ in series], [h / h0 for _, h in series], style, color=COLORS[o], lw=2,
                        label=f"{LABELS[o]}, {who}")
        ax.set_xlabel("time (s)")
        ax.set_ylabel(f"{name} entropy / its value at t = 0")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("The paper's hardware runs (dashed) beside the simulated arena (solid)")
    tmp = os.path.join(study, "fig_hardware_overlay.tmp.png")
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, os.path.join(study, "fig_hardware_overlay.png"))


def write(study):
    """Writes fig_hardware_overlay.png and hardware_comparison.md into the study folder."""
    roi, mp = read_ours(study)
    missing = [o for o in OBJECTIVES if o not in roi]
    if missing:
        print(f"hardware_comparison.py: {study}/curves.csv has no arena curves for {', '.join(missing)}; "
              "skipped", file=sys.stderr)
        return False
    paper_roi, paper_map = read_paper("hardware_roi_entropy.csv"), read_paper("hardware_map_entropy.csv")
    overlay_figure(study, paper_roi, paper_map, roi, mp)
    rows = verdicts(claims(paper_roi, paper_map), claims(roi, mp))
    lines = ["# The paper's hardware experiment beside the simulated arena", "",
             "The paper's values are measured on its plotted hardware curves (`data/paper/`, one run per "
             "objective); ours on the mean curves of this study's arena trials. Entropies are taken relative "
             f"to their value at t = 0 and compared over the paper's {WINDOW_S:.0f} s window.", "",
             "![overlay](fig_hardware_overlay.png)", "",
             "| claim | paper (its plotted data) | ours | verdict | rule |", "|---|---|---|---|---|"]
    lines += [f"| {c} | {p} | {o} | {v} | {r} |" for c, p, o, v, r in rows]
    tmp = os.path.join(study, "hardware_comparison.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, os.path.join(study, "hardware_comparison.md"))
    return True


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: hardware_comparison.py STUDY_DIR")
    sys.exit(0 if write(sys.argv[1]) else 1)


if __name__ == "__main__":
    main()
