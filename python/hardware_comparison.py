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
import json
import math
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


def size_band(excess):
    """(low, high): a size is reproduced from half to twice the excess the paper
    states, here as in report.md's rules (src/coexplore/experiments/claims.h)."""
    return excess / 2.0, 2.0 * excess


def ratio_band(ratio):
    """size_band of a ratio's excess over 1, as ratios."""
    low, high = size_band(ratio - 1.0)
    return 1.0 + low, 1.0 + high


# The stated sizes: ROI-CSQMI's ROI reduction twice OAVI's and 4x CSQMI's,
# OAVI's map reduction 75% more than ROI-CSQMI's.
ROI_VS_OAVI = ratio_band(2.0)    # 1.5 to 3
ROI_VS_CSQMI = ratio_band(4.0)   # 2.5 to 7
MAP_EXCESS = size_band(0.75)     # +37.5% to +150%


def read_paper(name):
    """{objective: [(t, H, 0)]} from a data/paper CSV (blank field: no point; one run, so no error)."""
    with open(os.path.join(PAPER_DIR, name)) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header = rows[0]
    out = {h: [] for h in header[1:]}
    for r in rows[1:]:
        for h, v in zip(header[1:], r[1:]):
            if v:
                out[h].append((float(r[0]), float(v), 0.0))
    return out


def seeds_per_objective(study, env):
    """{objective: trials} from summary.json (1 each if it is missing)."""
    path = os.path.join(study, "summary.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        groups = json.load(f).get("groups", [])
    return {g["objective"]: g["trials"] for g in groups if g.get("env", g.get("environment")) == env}


def read_ours(study, env="arena"):
    """({objective: [(t, ROI H, its standard error)]}, the same for map H): means over seeds."""
    n = seeds_per_objective(study, env)
    roi, mp = {}, {}
    with open(os.path.join(study, "curves.csv")) as f:
        for row in csv.DictReader(f):
            if row["env"] != env:
                continue
            o, t = row["objective"], float(row["t"])
            root_n = math.sqrt(max(1, n.get(o, 1)))
            roi.setdefault(o, []).append((t, float(row["roi_mean"]), float(row["roi_std"]) / root_n))
            mp.setdefault(o, []).append((t, float(row["map_mean"]), float(row["map_std"]) / root_n))
    return roi, mp


def at(series, t):
    """(H, standard error) of the last point at or before t."""
    value = series[0][1:]
    for point in series:
        if point[0] > t:
            break
        value = point[1:]
    return value


def reduction(series, t):
    """(H(0) - H(t)) / H(0) and its standard error (H(0), the human's scan, is the same for every seed)."""
    h0 = series[0][1]
    h, se = at(series, t)
    return (h0 - h) / h0, se / h0


def reduction_between(series, t0, t1):
    """(H(t0) - H(t1)) / H(0) and a standard error that ignores the correlation of the two times."""
    h0 = series[0][1]
    (a, sa), (b, sb) = at(series, t0), at(series, t1)
    return (a - b) / h0, math.hypot(sa, sb) / h0


def claims(roi, mp):
    """The measures behind the claims for one data set, each (value, standard
    error): relative map reduction at the window's end, relative ROI
    reductions at 15, ROI_TIME_S and 25 s, relative map reduction after 50 s."""
    return {
        "map": {o: reduction(mp[o], WINDOW_S) for o in OBJECTIVES},
        "roi": {o: reduction(roi[o], ROI_TIME_S) for o in OBJECTIVES},
        "roi15": {o: reduction(roi[o], 15.0) for o in OBJECTIVES},
        "roi25": {o: reduction(roi[o], 25.0) for o in OBJECTIVES},
        "after50": {o: reduction_between(mp[o], 50.0, WINDOW_S) for o in OBJECTIVES},
    }


def apart(a, b):
    """a is larger than b by more than two standard errors of the difference."""
    return a[0] - b[0] > 2.0 * math.hypot(a[1], b[1])


def ranking(measure, which, larger=True):
    """'yes' if `which` is the largest (smallest) by more than two standard
    errors, 'no' if another is so, 'tie' otherwise."""
    sign = 1.0 if larger else -1.0
    flip = {o: (sign * v, se) for o, (v, se) in measure.items()}
    others = [o for o in flip if o != which]
    if all(apart(flip[which], flip[o]) for o in others):
        return "yes"
    if any(apart(flip[o], flip[which]) for o in others):
        return "no"
    return "tie"


TIE = "not distinguishable (within two standard errors)"


def percent(m, o):
    v, se = m[o]
    return f"{LABELS[o]} {100 * v:.1f}%" + (f" ± {100 * se:.1f}" if se > 0 else "")


def verdicts(paper, ours):
    """[(claim, paper's measure, ours, verdict, rule)]."""
    rows = []
    # 1. CSQMI reduces the total map entropy fastest.
    def map_text(d):
        return ", ".join(percent(d["map"], o) for o in OBJECTIVES)
    rank = ranking(ours["map"], "csqmi")
    rows.append(("CSQMI reduces the total uncertainty fastest", map_text(paper), map_text(ours),
                 {"yes": "**reproduced**", "no": "not reproduced", "tie": TIE}[rank],
                 f"map entropy reduction at {WINDOW_S:.0f} s relative to H(0): CSQMI largest by more than two "
                 "standard errors of ours (± one standard error over seeds shown)"))
    # 2. ROI-CSQMI explores the ROI 2x as fast as OAVI and 4x as fast as CSQMI.
    def roi_text(d):
        r = d["roi"]
        tail = ""
        if r["oavi"][0] > 0 and r["csqmi"][0] > 0:
            tail = (f" (ROI-CSQMI {r['roi_csqmi'][0] / r['oavi'][0]:.1f}x OAVI's, "
                    f"{r['roi_csqmi'][0] / r['csqmi'][0]:.1f}x CSQMI's)")
        other = "; at 15 s / 25 s: " + ", ".join(
            f"{LABELS[o]} {100 * d['roi15'][o][0]:.0f} / {100 * d['roi25'][o][0]:.0f}%" for o in OBJECTIVES)
        return ", ".join(percent(r, o) for o in OBJECTIVES) + tail + other
    r = ours["roi"]
    rank = ranking(r, "roi_csqmi")
    size = rank == "yes" and r["oavi"][0] > 0 and r["csqmi"][0] > 0 and \
        ROI_VS_OAVI[0] <= r["roi_csqmi"][0] / r["oavi"][0] <= ROI_VS_OAVI[1] and \
        ROI_VS_CSQMI[0] <= r["roi_csqmi"][0] / r["csqmi"][0] <= ROI_VS_CSQMI[1]
    verdict = "**reproduced**" if size else {"yes": "**direction reproduced, size not**", "no": "not reproduced",
                                             "tie": TIE}[rank]
    rows.append(("ROI-CSQMI explores the ROI twice as fast as OAVI and 4x as fast as CSQMI",
                 roi_text(paper), roi_text(ours), verdict,
                 f"ROI entropy reduction at {ROI_TIME_S:.0f} s relative to H(0); direction if ROI-CSQMI's is largest "
                 f"by more than two standard errors, reproduced if also {ROI_VS_OAVI[0]:g}-{ROI_VS_OAVI[1]:g}x OAVI's "
                 f"and {ROI_VS_CSQMI[0]:g}-{ROI_VS_CSQMI[1]:g}x CSQMI's (half to twice the stated excess of 100% "
                 "and 300%)"))
    # 3. OAVI reduces the map entropy 75% more than ROI-CSQMI.
    def plus(d):
        return d["map"]["oavi"][0] / d["map"]["roi_csqmi"][0] - 1.0 if d["map"]["roi_csqmi"][0] > 0 else float("inf")
    p = plus(ours)
    more = apart(ours["map"]["oavi"], ours["map"]["roi_csqmi"])
    less = apart(ours["map"]["roi_csqmi"], ours["map"]["oavi"])
    verdict = ("**reproduced**" if more and MAP_EXCESS[0] <= p <= MAP_EXCESS[1]
               else "**direction reproduced, size not**" if more else "not reproduced" if less else TIE)
    rows.append(("OAVI reduces the map entropy 75% more than ROI-CSQMI",
                 f"+{100 * plus(paper):.0f}% (text: +75%)", f"{100 * p:+.0f}%", verdict,
                 f"reduction OAVI / reduction ROI-CSQMI - 1 at {WINDOW_S:.0f} s; direction if OAVI's reduction is "
                 f"larger by more than two standard errors, reproduced if also in [{100 * MAP_EXCESS[0]:+g}%, "
                 f"{100 * MAP_EXCESS[1]:+g}%] (half to twice 75%)"))
    # 4. ROI-CSQMI stops exploring once it reaches the ROI (the plateau after 50 s).
    def after_text(d):
        return ", ".join(percent(d["after50"], o) for o in OBJECTIVES)
    rank = ranking(ours["after50"], "roi_csqmi", larger=False)
    rows.append(("ROI-CSQMI plateaus: no actions outside the ROI once it is reached", after_text(paper),
                 after_text(ours), {"yes": "**reproduced**", "no": "not reproduced", "tie": TIE}[rank],
                 f"map entropy reduced between 50 s and {WINDOW_S:.0f} s, relative to H(0): ROI-CSQMI's smallest by "
                 "more than two standard errors (ranks only: an arena seen in full by 50 s leaves all three flat)"))
    return rows


def overlay_figure(study, paper_roi, paper_map, roi, mp):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, paper, ours, name in ((axes[0], paper_roi, roi, "ROI"), (axes[1], paper_map, mp, "map")):
        for o in OBJECTIVES:
            for series, style, who in ((paper[o], "--", "paper (hardware)"), (ours[o], "-", "ours (simulated arena)")):
                h0 = series[0][1]
                ax.plot([p[0] for p in series], [p[1] / h0 for p in series], style, color=COLORS[o], lw=2,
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
    short = [o for o in OBJECTIVES if roi[o][-1][0] < WINDOW_S]
    if short:
        print(f"hardware_comparison.py: the arena curves of {', '.join(short)} end before {WINDOW_S:.0f} s; "
              "skipped", file=sys.stderr)
        return False
    paper_roi, paper_map = read_paper("hardware_roi_entropy.csv"), read_paper("hardware_map_entropy.csv")
    overlay_figure(study, paper_roi, paper_map, roi, mp)
    rows = verdicts(claims(paper_roi, paper_map), claims(roi, mp))
    lines = ["# The paper's hardware experiment beside the simulated arena", "",
             "The paper's values are measured on its plotted hardware curves (`data/paper/`, one run per "
             "objective); ours on the mean curves of this study's arena trials, ± one standard error over "
             "seeds. Entropies are taken relative to their value at t = 0 and compared over the paper's "
             f"{WINDOW_S:.0f} s window. An order between objectives counts only when it exceeds two standard "
             "errors of the difference.", "",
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
