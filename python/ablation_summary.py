#!/usr/bin/python3
"""The ablation's table: each variant's verdict and size for the seven claims.

  ablation_summary.py OUT VARIANT [VARIANT ...]

Reads OUT/<variant>/study/report.md (the claims table each study writes) and
OUT/<variant>/study/trials.csv, and writes OUT/summary.md, OUT/summary.csv and
the figure OUT/summary.png (the verdicts of each variant as one bar):
per variant the number of claims reproduced (and in direction only), each
claim's verdict with our size, the collisions and the mean fallbacks per trial
of each objective (plans taken by planning.when_uninformative or a turn or
hover). Written atomically; a missing study is an error naming it.
"""
import csv
import io
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from sweep_summary import claims  # noqa: E402

SHORT = {"reproduced": "yes", "direction reproduced, size not": "dir", "not reproduced": "no",
         "not testable": "n/t"}


def verdict(cell):
    """'reproduced', 'direction reproduced, size not', ... without the bold marks."""
    return cell.strip().strip("*").strip()


def trial_stats(path):
    """(collisions, {objective: mean fallbacks per trial}, trials) of a trials.csv."""
    collisions, fallbacks, counts = 0, {}, {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            collisions += int(row["collisions"])
            o = row["objective"]
            fallbacks[o] = fallbacks.get(o, 0) + int(row["fallbacks"])
            counts[o] = counts.get(o, 0) + 1
    return collisions, {o: fallbacks[o] / counts[o] for o in fallbacks}, sum(counts.values())


def variant_row(out, name):
    study = os.path.join(out, name, "study")
    report, trials = os.path.join(study, "report.md"), os.path.join(study, "trials.csv")
    for p in (report, trials):
        if not os.path.exists(p):
            raise FileNotFoundError(f"{p} is missing (has the study of variant '{name}' run?)")
    table = claims(report)
    if not table:
        raise ValueError(f"{report}: no claims table")
    collisions, fallbacks, n = trial_stats(trials)
    return {"name": name, "claims": [(c, ours, verdict(v)) for c, ours, v in table], "collisions": collisions,
            "fallbacks": fallbacks, "trials": n}


def write_atomic(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def render(rows):
    """(summary.md, summary.csv) texts for the variants' rows."""
    names = [c for c, _, _ in rows[0]["claims"]]
    objectives = sorted({o for r in rows for o in r["fallbacks"]})
    md = ["# Ablation: the paper's claims under the choices it leaves open", "",
          "Each row is the paper's study with rooms filling the map box (configs/paper_sim_whole_box.yaml) with one choice changed "
          "(configs/ablation/variants.yaml). yes = reproduced, dir = direction reproduced and size not, "
          "no = not reproduced. Sizes and rules as in each study's report.md.", "",
          "| variant | trials | yes | dir | " + " | ".join(f"C{i + 1}" for i in range(len(names))) +
          " | collisions | " + " | ".join(f"fallbacks {o}" for o in objectives) + " |",
          "|---|---|---|---|" + "---|" * len(names) + "---|" + "---|" * len(objectives)]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["variant", "trials", "reproduced", "direction_only"] +
               [f"C{i + 1}_{k}" for i in range(len(names)) for k in ("verdict", "ours")] +
               ["collisions"] + [f"fallbacks_{o}" for o in objectives])
    for r in rows:
        if [c for c, _, _ in r["claims"]] != names:
            raise ValueError(f"variant '{r['name']}' judges other claims than '{rows[0]['name']}'")
        vs = [v for _, _, v in r["claims"]]
        yes, direction = vs.count("reproduced"), vs.count("direction reproduced, size not")
        cells = [f"{SHORT.get(v, v)}: {ours}" for _, ours, v in r["claims"]]
        fb = [f"{r['fallbacks'].get(o, float('nan')):.0f}" for o in objectives]
        md.append(f"| {r['name']} | {r['trials']} | {yes} | {direction} | " + " | ".join(cells) +
                  f" | {r['collisions']} | " + " | ".join(fb) + " |")
        w.writerow([r["name"], r["trials"], yes, direction] +
                   [x for _, ours, v in r["claims"] for x in (v, ours)] +
                   [r["collisions"]] + [f"{r['fallbacks'].get(o, float('nan')):.1f}" for o in objectives])
    md += ["", "Claims:", ""] + [f"- C{i + 1}: {c}" for i, c in enumerate(names)]
    return "\n".join(md) + "\n", buf.getvalue()


def write_figure(rows, path):
    """A bar per variant: its claims reproduced, in direction only and not, and its collisions."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = [r["name"].replace("+", "\n+ ") for r in rows]  # a combined variant: one choice a line
    counts = {k: [[v for _, _, v in r["claims"]].count(k) for r in rows]
              for k in ("reproduced", "direction reproduced, size not", "not reproduced", "not testable")}
    fig, ax = plt.subplots(figsize=(8, 0.55 * len(rows) + 1.2))
    left = [0] * len(rows)
    for key, colour in (("reproduced", "#2a9d4b"), ("direction reproduced, size not", "#e9a23b"),
                        ("not reproduced", "#c8443c"), ("not testable", "#999999")):
        ax.barh(names, counts[key], left=left, color=colour, label=key)
        left = [a + b for a, b in zip(left, counts[key])]
    for i, r in enumerate(rows):
        if r["collisions"]:
            ax.text(left[i] + 0.1, i, f"{r['collisions']} collisions", va="center", fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel(f"claims of the paper ({len(rows[0]['claims'])})")
    ax.set_title("Ablation: the paper's claims under each variant", pad=28)
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=4, fontsize=8, frameon=False)
    ax.tick_params(axis="y", labelsize=8)
    tmp = path + ".tmp"
    fig.savefig(tmp, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: ablation_summary.py OUT VARIANT [VARIANT ...]")
    out = sys.argv[1]
    try:
        rows = [variant_row(out, n) for n in sys.argv[2:]]
        md, table = render(rows)
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"ablation_summary.py: {e}")
    write_atomic(os.path.join(out, "summary.md"), md)
    write_atomic(os.path.join(out, "summary.csv"), table)
    write_figure(rows, os.path.join(out, "summary.png"))


if __name__ == "__main__":
    main()
