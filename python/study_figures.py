#!/usr/bin/python3
"""Figures of a coexplore study folder (run with Debian's /usr/bin/python3).

  fig_entropy_<env>.png  ROI and map entropy against time, mean and one-std band
                         per objective (the paper's figure 5)
  fig_trajectories.png   top-down trajectories of one seed per environment at
                         several times, with the human's FoV (figure 7); a
                         moving human's walk and view points too
  fig_planning_time.png  planning time per objective (Table II)
  fig_hardware_overlay.png, hardware_comparison.md
                         for a study with the arena: the paper's hardware runs
                         beside it (hardware_comparison.py)
Reads curves.csv, trials.csv, summary.json and trials/*/*/seed_*/timeseries.csv.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"csqmi": (0.8, 0.31, 0.11), "roi_csqmi": (0.0, 0.17, 1.0), "oavi": (0.25, 0.5, 0.3)}
LABELS = {"csqmi": "CSQMI", "roi_csqmi": "ROI-CSQMI", "oavi": "OAVI"}


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def read_curves(study):
    curves = {}
    with open(os.path.join(study, "curves.csv")) as f:
        for row in csv.DictReader(f):
            key = (row["env"], row["objective"])
            c = curves.setdefault(key, {k: [] for k in ("t", "roi_mean", "roi_std", "map_mean", "map_std")})
            for k in c:
                c[k].append(float(row[k]))
    return curves


def entropy_figures(study, curves):
    envs = sorted({e for e, _ in curves}, key=lambda e: [k[0] for k in curves].index(e))
    for env in envs:
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
        for (e, obj), c in curves.items():
            if e != env:
                continue
            for ax, kind in zip(axes, ("roi", "map")):
                m, s = c[kind + "_mean"], c[kind + "_std"]
                ax.plot(c["t"], m, color=COLORS.get(obj), label=LABELS.get(obj, obj), lw=2)
                ax.fill_between(c["t"], [a - b for a, b in zip(m, s)], [a + b for a, b in zip(m, s)],
                                color=COLORS.get(obj), alpha=0.2, lw=0)
        axes[0].set_ylabel("ROI entropy (bits)")
        axes[1].set_ylabel("map entropy (bits)")
        for ax in axes:
            ax.set_xlabel("time (s)")
            ax.grid(alpha=0.3)
        axes[0].legend()
        fig.suptitle(f"{env}: mean and one standard deviation over seeds")
        # No ':' in a file name ("cave:7" -> "cave_7"), as report.md links it (experiments/report.cc).
        save(fig, os.path.join(study, f"fig_entropy_{env.replace(':', '_')}.png"))


def read_series(path):
    with open(path) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def draw_human_walk(ax, summary):
    """A moving human: the walk, each view's position (numbered) and the FoV
    of every view that added ROI. Returns whether there was one to draw."""
    path = summary.get("human_path_xy")
    views = summary.get("human_views") or []
    if not path or len(views) < 2:
        return False
    ax.plot([p[0] for p in path], [p[1] for p in path], "-", color="tab:blue", lw=1.2, alpha=0.8)
    for k, v in enumerate(views):
        if k > 0 and v["roi_marked"] > 0:
            fov = v["fov_xy"]
            ax.plot([p[0] for p in fov], [p[1] for p in fov], ":", color="tab:blue", lw=0.6, alpha=0.6)
    # One marker per distinct position (a standing human sends the same view again).
    seen = []
    for v in views:
        xy = (round(v["x"], 2), round(v["y"], 2))
        if xy in seen:
            continue
        seen.append(xy)
        ax.plot(v["x"], v["y"], "s", color="tab:blue", ms=3)
        ax.annotate(f"{int(v['t'])}", (v["x"], v["y"]), fontsize=5, color="tab:blue",
                    xytext=(2, -6), textcoords="offset points")
    return True


def trajectory_figure(study, curves):
    envs = []
    for e, _ in curves:
        if e not in envs:
            envs.append(e)
    objectives = []
    for _, o in curves:
        if o not in objectives:
            objectives.append(o)
    if not envs:
        return
    fig, axes = plt.subplots(len(envs), len(objectives), figsize=(3.4 * len(objectives), 3.4 * len(envs)),
                             squeeze=False)
    walks = False
    for i, env in enumerate(envs):
        for j, obj in enumerate(objectives):
            ax = axes[i][j]
            folder = os.path.join(study, "trials", env, obj)
            seeds = sorted(os.listdir(folder)) if os.path.isdir(folder) else []
            seeds = [s for s in seeds if os.path.exists(os.path.join(folder, s, "summary.json"))]
            if not seeds:
                ax.set_axis_off()
                continue
            trial = os.path.join(folder, seeds[0])
            rows = read_series(os.path.join(trial, "timeseries.csv"))
            summary = json.load(open(os.path.join(trial, "summary.json")))
            fov = summary.get("human_fov_xy")
            if fov:
                xs = [p[0] for p in fov] + [fov[0][0]]
                ys = [p[1] for p in fov] + [fov[0][1]]
                ax.plot(xs, ys, "--", color="0.5", lw=1)
            walks = draw_human_walk(ax, summary) or walks
            obstacles = summary.get("occupied_xy")
            if obstacles:
                ax.scatter([p[0] for p in obstacles], [p[1] for p in obstacles], s=1, color="k", marker="s")
            t_end = rows[-1]["t"]
            marks = [t for t in (30, 60, 120, 300, 600) if t <= t_end] or [t_end]
            cmap = plt.get_cmap("viridis")
            for k in range(1, len(rows)):
                a, b = rows[k - 1], rows[k]
                ax.plot([a["x"], b["x"]], [a["y"], b["y"]], color=cmap(b["t"] / max(t_end, 1)), lw=1.5)
            for t in marks:
                r = min(rows, key=lambda r: abs(r["t"] - t))
                ax.plot(r["x"], r["y"], "o", color=cmap(r["t"] / max(t_end, 1)), ms=4)
                ax.annotate(f"{int(t)}s", (r["x"], r["y"]), fontsize=6)
            ax.plot(rows[0]["x"], rows[0]["y"], "r^", ms=6)
            ax.set_aspect("equal")
            ax.set_title(f"{env} / {LABELS.get(obj, obj)} / {seeds[0]}", fontsize=8)
            ax.tick_params(labelsize=6)
    # A single-view study keeps the title its committed figures have.
    fig.suptitle("Top-down trajectories (colour: time; dashed: the human's FoV; black: occupied cells at the end"
                 + ("; blue: a moving human's walk, views (s) and their FoVs)" if walks else ")"))
    save(fig, os.path.join(study, "fig_trajectories.png"))


def planning_figure(study):
    groups = json.load(open(os.path.join(study, "summary.json")))["groups"]
    by_obj = {}
    for g in groups:
        if g["trials"]:
            by_obj.setdefault(g["objective"], []).append(g["plan_ms"]["mean"])
    if not by_obj:
        return
    fig, ax = plt.subplots(figsize=(5, 3))
    names = list(by_obj)
    means = [sum(v) / len(v) for v in by_obj.values()]
    ax.bar([LABELS.get(n, n) for n in names], means, color=[COLORS.get(n) for n in names])
    for k, m in enumerate(means):
        ax.text(k, m, f"{m:.2f} ms", ha="center", va="bottom")
    ax.set_ylabel("planning time per step (ms)")
    ax.set_title("Planning time (the paper's Table II: 27 / 22 / 36 ms on the robot)")
    save(fig, os.path.join(study, "fig_planning_time.png"))


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: study_figures.py STUDY_DIR")
    study = sys.argv[1]
    curves = read_curves(study)
    entropy_figures(study, curves)
    trajectory_figure(study, curves)
    planning_figure(study)
    if any(env == "arena" for env, _ in curves):
        # The paper's hardware runs beside the simulated arena (section IV-B).
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import hardware_comparison

        hardware_comparison.write(study)


if __name__ == "__main__":
    main()
