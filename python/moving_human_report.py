#!/usr/bin/python3
"""A moving-human study beside the single-view study of the same seeds.

  moving_human_report.py STUDY SINGLE_VIEW_TRIALS_CSV

Reads STUDY/trials/<env>/<objective>/seed_<n>/summary.json (trials run with a
walking human, configs/moving_human.yaml) and the single-view trials.csv of
the same configuration (docs/results/paper_sim_whole_box/trials.csv), and writes
STUDY/moving_human.md: per environment and objective, means over the seeds of

  - how fast the robot explores each later view's hidden new ROI (the cells it
    added that the human could not see and no later view saw): views counted,
    the share halved, the mean time from the view to half observed;
  - whether the robot follows the human's attention: the share of seconds it
    is inside the newest view's frustum, the share of the cells it observed
    first that lay in the newest view's frustum;
  - the first view's ROI entropy at the end beside the single-view trials'
    ROI entropy of the same seeds (the same region), and the map entropy.
"""
import csv
import glob
import json
import os
import sys

LABELS = {"csqmi": "CSQMI", "roi_csqmi": "ROI-CSQMI", "oavi": "OAVI"}


def mean(values):
    values = [v for v in values if v is not None]
    return sum(values) / len(values) if values else None


def fmt(v, digits=0, percent=False):
    if v is None:
        return "-"
    return f"{100 * v:.{digits}f}%" if percent else f"{v:.{digits}f}"


def read_study(study):
    """{(env, objective): [summary, ...]} in seed order, and the env/objective order."""
    groups, envs, objectives = {}, [], []
    for path in sorted(glob.glob(os.path.join(study, "trials", "*", "*", "seed_*", "summary.json"))):
        parts = path.split(os.sep)
        env, objective = parts[-4], parts[-3]
        with open(path) as f:
            s = json.load(f)
        if "human_views" not in s:
            sys.exit(f"{path}: no human_views (not a moving-human trial)")
        groups.setdefault((env, objective), []).append(s)
        if env not in envs:
            envs.append(env)
        if objective not in objectives:
            objectives.append(objective)
    if not groups:
        sys.exit(f"{study}: no finished trials under trials/")
    order = [o for o in LABELS if o in objectives] + [o for o in objectives if o not in LABELS]
    return groups, envs, order


def read_single_view(path):
    """{(env, objective, seed): row} of a study's trials.csv."""
    with open(path) as f:
        return {(r["env"], r["objective"], int(r["seed"])): r for r in csv.DictReader(f)}


def group_row(summaries, single):
    views = sum(s["new_roi_views"] for s in summaries)
    halved = sum(s["new_roi_halved"] for s in summaries)
    half_times = [v["half_time_s"] for s in summaries for k, v in enumerate(s["human_views"])
                  if k > 0 and v["hidden_new_cells"] - v["seen_by_later_views"] >= 100 and v["half_time_s"] >= 0]
    baseline = [single.get((s["env"], s["objective"], s["seed"])) for s in summaries]
    return {
        "seeds": len(summaries),
        "views": views / len(summaries),
        "halved": halved / views if views else None,
        "half_time": mean(half_times),
        "in_view": mean([s["time_in_latest_view_fraction"] for s in summaries]),
        "obs_in_view": mean([s["robot_observations_in_latest_view_fraction"] for s in summaries]),
        "first_roi": mean([s["first_view_roi_entropy_bits"] for s in summaries]),
        "single_roi": mean([float(b["roi_entropy_final"]) if b else None for b in baseline]),
        "union_roi": mean([s["roi_entropy_final"] for s in summaries]),
        "map": mean([s["map_entropy_final"] for s in summaries]),
        "single_map": mean([float(b["map_entropy_final"]) if b else None for b in baseline]),
        "baseline_seeds": sum(b is not None for b in baseline),
    }


def table(rows):
    out = ["| env | objective | later views with hidden new ROI | halved | half time (s) | time in newest view |"
           " robot's new cells in newest view | first view's ROI entropy (bits) | single view, same seeds |"
           " union ROI entropy | map entropy | single view |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for env, objective, r in rows:
        out.append(f"| {env} | {LABELS.get(objective, objective)} | {fmt(r['views'], 1)} | {fmt(r['halved'], 0, True)}"
                   f" | {fmt(r['half_time'], 1)} | {fmt(r['in_view'], 1, True)} | {fmt(r['obs_in_view'], 1, True)}"
                   f" | {fmt(r['first_roi'])} | {fmt(r['single_roi'])} | {fmt(r['union_roi'])} | {fmt(r['map'])}"
                   f" | {fmt(r['single_map'])} |")
    return out


def write(study, single_csv):
    groups, envs, objectives = read_study(study)
    single = read_single_view(single_csv)
    rows = [(e, o, group_row(groups[(e, o)], single)) for e in envs for o in objectives if (e, o) in groups]
    overall = []
    for o in objectives:
        summaries = [s for e in envs for s in groups.get((e, o), [])]
        overall.append(("all", o, group_row(summaries, single)))
    seeds = sorted({s["seed"] for g in groups.values() for s in g})
    example = next(iter(groups.values()))[0]
    views = example["human_views"]
    lines = ["# A moving human beside the single view", "",
             f"{len(seeds)} seeds ({seeds[0]}-{seeds[-1]}) per environment and objective; "
             f"{len(views)} views per trial (every {views[1]['t'] - views[0]['t']:.0f} s). Single view: "
             f"`{single_csv}` rows of the same seeds "
             f"({min(r['baseline_seeds'] for _, _, r in rows)} or more per group).", "",
             "Hidden new ROI: the cells a later view added to the ROI that its own scan left unknown and no later "
             "view observed (the robot's to explore; views with at least 100 such cells count). Half time: seconds "
             "from the view until the robot had observed half of them. First view's ROI entropy: the single view's "
             "region, so it sits beside the single-view trials' ROI entropy.", "",
             "## Per environment", ""] + table(rows) + ["", "## Over the environments", ""] + table(overall) + [""]
    path = os.path.join(study, "moving_human.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(path + ".tmp", path)
    return path


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: moving_human_report.py STUDY SINGLE_VIEW_TRIALS_CSV")
    print(write(sys.argv[1], sys.argv[2]))


if __name__ == "__main__":
    main()
