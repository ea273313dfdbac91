#include "coexplore/experiments/report.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "coexplore/base/atomic_file.h"

namespace coexplore {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kReproduced: return "reproduced";
    case Verdict::kDirectionOnly: return "direction reproduced, size not";
    case Verdict::kNotReproduced: return "not reproduced";
    case Verdict::kNotTestable: return "not testable with this study";
  }
  return "?";
}

namespace {

using Table = std::map<std::string, std::map<std::string, const GroupStats*>>;  // env -> objective

Table index(const std::vector<GroupStats>& groups) {
  Table t;
  for (const auto& g : groups)
    if (g.trials > 0) t[g.env][g.objective] = &g;
  return t;
}

// Environments holding every listed objective.
std::vector<std::string> envs_with(const Table& t, std::initializer_list<const char*> objectives) {
  std::vector<std::string> out;
  for (const auto& [env, objs] : t) {
    bool all = true;
    for (const char* o : objectives) all = all && objs.count(o);
    if (all) out.push_back(env);
  }
  return out;
}

// ROI entropy reduction (bits) by second `sec` (or the end).
double roi_reduction_at(const GroupStats& g, int sec) {
  const size_t k = std::min<size_t>(static_cast<size_t>(sec), g.roi_mean.size() - 1);
  return g.roi_mean.front() - g.roi_mean[k];
}
double map_reduction_at(const GroupStats& g, int sec) {
  const size_t k = std::min<size_t>(static_cast<size_t>(sec), g.map_mean.size() - 1);
  return g.map_mean.front() - g.map_mean[k];
}

double average(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / v.size();
}

std::string per_env(const std::vector<std::string>& envs, const std::vector<double>& v, const char* fmtspec) {
  std::string s;
  for (size_t i = 0; i < envs.size(); ++i) s += fmt::format(fmt::runtime(std::string("{}: ") + fmtspec + "; "), envs[i], v[i]);
  return s;
}

}  // namespace

std::vector<ClaimCheck> check_claims(const std::vector<GroupStats>& groups, double duration_s) {
  const Table t = index(groups);
  const int end = static_cast<int>(std::lround(duration_s));
  const int early = std::min(60, end);
  std::vector<ClaimCheck> out;

  {  // 1. ROI entropy reduced ~3x faster by ROI-CSQMI and OAVI than by CSQMI.
    ClaimCheck c{"ROI-CSQMI and OAVI reduce ROI entropy about 3x faster than CSQMI", "about 3x", "", Verdict::kNotTestable,
                 fmt::format("ratio of ROI entropy reductions at {} s, averaged over environments; reproduced if both in [2, 4.5], direction if both > 1", early)};
    const auto envs = envs_with(t, {"csqmi", "roi_csqmi", "oavi"});
    if (!envs.empty()) {
      std::vector<double> r_roi, r_oavi;
      for (const auto& e : envs) {
        const double base = std::max(roi_reduction_at(*t.at(e).at("csqmi"), early), 1e-9);
        r_roi.push_back(roi_reduction_at(*t.at(e).at("roi_csqmi"), early) / base);
        r_oavi.push_back(roi_reduction_at(*t.at(e).at("oavi"), early) / base);
      }
      const double a = average(r_roi), b = average(r_oavi);
      c.ours = fmt::format("ROI-CSQMI {:.2f}x, OAVI {:.2f}x ({})", a, b, per_env(envs, r_roi, "{:.2f}x"));
      c.verdict = (a >= 2 && a <= 4.5 && b >= 2 && b <= 4.5) ? Verdict::kReproduced
                  : (a > 1 && b > 1)                          ? Verdict::kDirectionOnly
                                                              : Verdict::kNotReproduced;
    }
    out.push_back(c);
  }
  {  // 2. ROI-CSQMI slightly beats OAVI on ROI entropy.
    ClaimCheck c{"ROI-CSQMI slightly outperforms OAVI on ROI entropy", "", "", Verdict::kNotTestable,
                 "mean ROI entropy over the whole trial (area under the curve / duration), averaged over environments: ROI-CSQMI <= OAVI"};
    const auto envs = envs_with(t, {"roi_csqmi", "oavi"});
    if (!envs.empty()) {
      std::vector<double> a, b;
      for (const auto& e : envs) {
        a.push_back(average(t.at(e).at("roi_csqmi")->roi_mean));
        b.push_back(average(t.at(e).at("oavi")->roi_mean));
      }
      c.ours = fmt::format("ROI-CSQMI {:.1f} bits, OAVI {:.1f} bits", average(a), average(b));
      c.verdict = average(a) <= average(b) ? Verdict::kReproduced : Verdict::kNotReproduced;
    }
    out.push_back(c);
  }
  {  // 2b. ROI-CSQMI stays in the ROI once inside; OAVI leaves it.
    ClaimCheck c{"ROI-CSQMI stays in the ROI once inside, OAVI leaves it after enough views", "", "", Verdict::kNotTestable,
                 "fraction of the time after first entering the human's view frustum spent inside it: ROI-CSQMI > OAVI"};
    const auto envs = envs_with(t, {"roi_csqmi", "oavi"});
    if (!envs.empty()) {
      std::vector<double> a, b;
      for (const auto& e : envs) {
        a.push_back(t.at(e).at("roi_csqmi")->time_in_roi_fraction.mean);
        b.push_back(t.at(e).at("oavi")->time_in_roi_fraction.mean);
      }
      c.ours = fmt::format("ROI-CSQMI {:.2f}, OAVI {:.2f}", average(a), average(b));
      c.verdict = average(a) > average(b) ? Verdict::kReproduced : Verdict::kNotReproduced;
    }
    out.push_back(c);
  }
  {  // 3. CSQMI reduces total map entropy fastest.
    // "Fastest" is a rate, so it is judged on the whole curve (its mean over
    // the trial, as claim 2 judges the ROI curve); the reductions at the end
    // are shown beside it, and claim 4 judges those.
    ClaimCheck c{"CSQMI reduces the total map entropy fastest", "", "", Verdict::kNotTestable,
                 "mean map entropy reduction over the whole trial (area under the curve / duration): CSQMI largest in "
                 "every environment (direction: on average)"};
    const auto envs = envs_with(t, {"csqmi", "roi_csqmi", "oavi"});
    if (!envs.empty()) {
      int wins = 0;
      std::vector<double> cs, ro, oa, cs_end, ro_end, oa_end;
      for (const auto& e : envs) {
        auto mean_reduction = [&](const char* o) {
          const GroupStats& g = *t.at(e).at(o);
          return g.map_mean.front() - average(g.map_mean);
        };
        cs.push_back(mean_reduction("csqmi"));
        ro.push_back(mean_reduction("roi_csqmi"));
        oa.push_back(mean_reduction("oavi"));
        cs_end.push_back(map_reduction_at(*t.at(e).at("csqmi"), end));
        ro_end.push_back(map_reduction_at(*t.at(e).at("roi_csqmi"), end));
        oa_end.push_back(map_reduction_at(*t.at(e).at("oavi"), end));
        wins += cs.back() > ro.back() && cs.back() > oa.back();
      }
      c.ours = fmt::format(
          "mean reductions CSQMI {:.0f}, ROI-CSQMI {:.0f}, OAVI {:.0f} bits; CSQMI largest in {}/{} environments "
          "(at {} s: CSQMI {:.0f}, ROI-CSQMI {:.0f}, OAVI {:.0f})",
          average(cs), average(ro), average(oa), wins, envs.size(), end, average(cs_end), average(ro_end),
          average(oa_end));
      c.verdict = wins == static_cast<int>(envs.size())                  ? Verdict::kReproduced
                  : (average(cs) > average(ro) && average(cs) > average(oa)) ? Verdict::kDirectionOnly
                                                                           : Verdict::kNotReproduced;
    }
    out.push_back(c);
  }
  {  // 4. OAVI reduces map entropy 56% more than ROI-CSQMI.
    ClaimCheck c{"By the end OAVI has reduced map entropy 56% more than ROI-CSQMI (hardware: 75%)", "+56%", "",
                 Verdict::kNotTestable,
                 fmt::format("(reduction OAVI / reduction ROI-CSQMI - 1) at {} s, averaged over environments; reproduced if in [+28%, +112%], direction if > 0", end)};
    const auto envs = envs_with(t, {"roi_csqmi", "oavi"});
    if (!envs.empty()) {
      std::vector<double> r;
      for (const auto& e : envs) {
        r.push_back(map_reduction_at(*t.at(e).at("oavi"), end) /
                        std::max(map_reduction_at(*t.at(e).at("roi_csqmi"), end), 1e-9) - 1.0);
      }
      const double a = average(r);
      c.ours = fmt::format("{:+.0f}% ({})", 100 * a, per_env(envs, r, "{:+.2f}"));
      c.verdict = (a >= 0.28 && a <= 1.12) ? Verdict::kReproduced : a > 0 ? Verdict::kDirectionOnly : Verdict::kNotReproduced;
    }
    out.push_back(c);
  }
  {  // 5. OAVI explores the occluded region closest to the human first.
    ClaimCheck c{"OAVI explores the occluded region closest to the human first", "", "", Verdict::kNotTestable,
                 "mean distance from the human of the first 100 occluded ROI cells the robot observes: OAVI < ROI-CSQMI"};
    const auto envs = envs_with(t, {"roi_csqmi", "oavi"});
    if (!envs.empty()) {
      std::vector<double> a, b;
      for (const auto& e : envs) {
        a.push_back(t.at(e).at("oavi")->early_occluded_distance_m.mean);
        b.push_back(t.at(e).at("roi_csqmi")->early_occluded_distance_m.mean);
      }
      c.ours = fmt::format("OAVI {:.2f} m, ROI-CSQMI {:.2f} m", average(a), average(b));
      c.verdict = average(a) < average(b) ? Verdict::kReproduced : Verdict::kNotReproduced;
    }
    out.push_back(c);
  }
  {  // 6. Planning times close across objectives.
    ClaimCheck c{"Planning times are close across objectives", "CSQMI 27 ms, ROI-CSQMI 22 ms, OAVI 36 ms (robot computer)", "",
                 Verdict::kNotTestable, "largest / smallest mean planning time over objectives <= 2"};
    std::map<std::string, std::vector<double>> ms;
    for (const auto& g : groups)
      if (g.trials > 0) ms[g.objective].push_back(g.plan_ms.mean);
    if (ms.size() > 1) {
      double lo = 1e300, hi = 0;
      for (const auto& [o, v] : ms) {
        const double m = average(v);
        lo = std::min(lo, m);
        hi = std::max(hi, m);
        c.ours += fmt::format("{} {:.2f} ms; ", o, m);
      }
      c.verdict = hi <= 2 * lo ? Verdict::kReproduced : Verdict::kNotReproduced;
    }
    out.push_back(c);
  }
  return out;
}

void write_report(const std::filesystem::path& dir, const StudyPlan& plan, const std::vector<GroupStats>& groups,
                  const std::vector<ClaimCheck>& claims, size_t trials_found, const std::string& note) {
  std::string md = "# coexplore study report\n\n";
  md += fmt::format("{} environments x {} objectives x {} seeds, {} s each: {} of {} trials finished.\n\n",
                    plan.environments.size(), plan.objectives.size(), plan.seeds, plan.duration_s, trials_found,
                    plan.trials().size());
  if (!note.empty()) md += note + "\n\n";
  md += "## The paper's claims beside ours\n\n| claim | paper | ours | verdict | rule |\n|---|---|---|---|---|\n";
  for (const auto& c : claims) {
    md += fmt::format("| {} | {} | {} | **{}** | {} |\n", c.claim, c.paper, c.ours, to_string(c.verdict), c.rule);
  }
  md += "\n## Per environment\n\nEntropies in bits, mean ± std over seeds.\n\n";
  for (const auto& env : plan.environments) {
    md += fmt::format("### {}\n\n![entropy](fig_entropy_{}.png)\n\n", env, env);
    md += "| objective | trials | ROI H(0) |";
    std::vector<int> secs;
    for (int s : {60, 120, 300, 600})
      if (s <= plan.duration_s + 1e-9) secs.push_back(s);
    for (int s : secs) md += fmt::format(" ROI H({}) |", s);
    for (int s : secs) md += fmt::format(" map H({}) |", s);
    md += " t½ ROI (s) | map ΔH | in-ROI | collisions |\n|---|---|---|";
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
                        g.roi_halved ? fmt::format("{:.0f} ({}/{})", g.roi_half_time_s.mean, g.roi_halved, g.trials) : "never",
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
