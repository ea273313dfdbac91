#include "coexplore/experiments/report.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "coexplore/base/atomic_file.h"

namespace coexplore {

namespace {

// The rules table: every threshold a verdict above rests on.
std::string rules_section(double duration_s) {
  std::string md =
      "\n### Rules\n\nValues are taken per environment and averaged over the environments that hold every "
      "objective a rule names. A band is half to twice the excess the paper states.\n\n"
      "| rule | quantity | comparison | reproduced if | direction if | why | python/hardware_comparison.py |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const auto& r : claim_rules()) {
    const RuleText t = describe(r, duration_s);
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", r.id, t.quantity, t.comparison, t.reproduced,
                      t.direction, r.why, r.hardware);
  }
  md += "\nThese rules decide on means alone, where python/hardware_comparison.py counts an order only beyond "
        "two standard errors of the difference: two of them (roi_csqmi_beats_oavi, csqmi_map_fastest) judge "
        "whole-curve means, whose standard error the aggregates do not hold (curves.csv has a spread per second, "
        "not per trial), and one rule for all seven keeps their verdicts comparable. A verdict here can thus rest "
        "on a difference within the seeds' spread, which the tables below give.\n";
  return md;
}

// Claim 5 is worded two ways in the paper: "56% lower" final map entropy
// (section IV-A) and "56% more" reduction (figure caption). Both, per
// environment that ran OAVI and ROI-CSQMI, from the mean curves' last second.
std::string claim5_readings(const StudyPlan& plan, const std::vector<GroupStats>& groups) {
  auto find = [&](const std::string& env, const char* objective) -> const GroupStats* {
    for (const auto& g : groups)
      if (g.env == env && g.objective == objective && !g.map_mean.empty()) return &g;
    return nullptr;
  };
  std::string rows;
  for (const auto& env : plan.environments) {
    const GroupStats* oavi = find(env, "oavi");
    const GroupStats* roi = find(env, "roi_csqmi");
    if (!oavi || !roi) continue;
    const double h_oavi = oavi->map_mean.back(), h_roi = roi->map_mean.back();
    const double r_oavi = oavi->map_mean.front() - h_oavi, r_roi = roi->map_mean.front() - h_roi;
    rows += fmt::format("| {} | {:+.0f}% | {:.1f}% |\n", env, r_roi > 0 ? 100.0 * (r_oavi / r_roi - 1.0) : NAN,
                        h_roi > 0 ? 100.0 * (1.0 - h_oavi / h_roi) : NAN);
  }
  if (rows.empty()) return "";
  return "\n### Claim 5 read two ways\n\nThe paper states claim 5 as a 56% lower final map entropy (section IV-A) "
         "and as 56% more map entropy reduction (the figure's caption); its hardware data favour the reduction "
         "reading (+88% more reduction, 18% lower final entropy). oavi_map_56 judges the reduction.\n\n"
         "| environment | OAVI's reduction over ROI-CSQMI's | OAVI's final map entropy below ROI-CSQMI's |\n"
         "|---|---|---|\n" + rows;
}

}  // namespace

void write_report(const std::filesystem::path& dir, const StudyPlan& plan, const std::vector<GroupStats>& groups,
                  const std::vector<ClaimCheck>& claims, size_t trials_found, const std::string& note) {
  std::string md = "# coexplore study report\n\n";
  md += fmt::format("{} environments x {} objectives x {} seeds, {} s each: {} of {} trials finished.\n\n",
                    plan.environments.size(), plan.objectives.size(), plan.seeds, plan.duration_s, trials_found,
                    plan.trials().size());
  if (!note.empty()) md += note + "\n\n";
  md += "## The paper's claims beside ours\n\n| claim | paper | ours | verdict | rule |\n|---|---|---|---|---|\n";
  for (const auto& c : claims) {
    md += fmt::format("| {} | {} | {} | **{}** | {} |\n", c.claim, c.paper, c.ours, to_string(c.verdict), c.id);
  }
  md += claim5_readings(plan, groups);
  md += rules_section(plan.duration_s);
  md += "\n## Per environment\n\nEntropies in bits, mean ± std over seeds.\n\n";
  for (const auto& env : plan.environments) {
    // The figure's file name (python/study_figures.py): "cave:7" -> "cave_7", no ':' in a path.
    std::string stem = env;
    std::replace(stem.begin(), stem.end(), ':', '_');
    md += fmt::format("### {}\n\n![entropy](fig_entropy_{}.png)\n\n", env, stem);
    md += "| objective | trials | ROI H(0) |";
    std::vector<int> secs;
    for (int s : {60, 120, 300, 600})
      if (s <= plan.duration_s + 1e-9) secs.push_back(s);
    for (int s : secs) md += fmt::format(" ROI H({}) |", s);
    for (int s : secs) md += fmt::format(" map H({}) |", s);
    md += " t90 ROI (s) | map ΔH | in-ROI | collisions |\n|---|---|---|";
    for (size_t i = 0; i < 2 * secs.size(); ++i) md += "---|";
    md += "---|---|---|---|\n";
    for (const auto& g : groups) {
      if (g.env != env) continue;
      md += fmt::format("| {} | {} | {:.0f} |", g.objective, g.trials, g.roi_entropy_initial.mean);
      for (int s : secs) {
        auto it = g.roi_entropy_at.find(s);
        md += it == g.roi_entropy_at.end() ? " |" : fmt::format(" {:.0f} ± {:.0f} |", it->second.mean, it->second.std);
      }
      for (int s : secs) {
        auto it = g.map_entropy_at.find(s);
        md += it == g.map_entropy_at.end() ? " |" : fmt::format(" {:.0f} ± {:.0f} |", it->second.mean, it->second.std);
      }
      md += fmt::format(" {} | {:.0f} ± {:.0f} | {:.2f} | {} |\n",
                        g.roi_t90_s.n ? fmt::format("{:.0f} ({}/{})", g.roi_t90_s.mean, g.roi_t90_s.n, g.trials) : "never",
                        g.map_entropy_reduction.mean, g.map_entropy_reduction.std, g.time_in_roi_fraction.mean,
                        g.collisions);
    }
    md += "\n";
  }
  md += "## Planning time (the paper's Table II)\n\n| objective | this machine (ms, mean ± std of trial means) | paper, robot computer |\n|---|---|---|\n";
  const std::map<std::string, std::string> paper = {{"csqmi", "27 ± 20 ms"}, {"roi_csqmi", "22 ± 20 ms"}, {"oavi", "36 ± 30 ms"}};
  for (const auto& o : plan.objectives) {
    std::vector<double> v;
    for (const auto& g : groups)
      if (g.objective == o && g.trials > 0) v.push_back(g.plan_ms.mean);
    const MeanStd m = mean_std(v);
    md += fmt::format("| {} | {:.2f} ± {:.2f} | {} |\n", o, m.mean, m.std, paper.count(o) ? paper.at(o) : "");
  }
  md += "\n## Trajectories (the paper's figure 7)\n\n![trajectories](fig_trajectories.png)\n";
  if (std::find(plan.environments.begin(), plan.environments.end(), "arena") != plan.environments.end()) {
    // python/hardware_comparison.py (run with the figures) measures the paper's
    // hardware claims on its plotted curves and on this study's arena.
    md += "\n## The paper's hardware experiment (section IV-B)\n\nThe arena trials beside the paper's "
          "hardware curves, claim by claim: [hardware_comparison.md](hardware_comparison.md), written with the "
          "figures by python/hardware_comparison.py once every objective has run the paper's 99 s.\n\n"
          "![hardware](fig_hardware_overlay.png)\n";
  }
  write_file_atomic(dir / "report.md", md);
}

}  // namespace coexplore
