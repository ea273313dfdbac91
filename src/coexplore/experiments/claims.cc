#include "coexplore/experiments/claims.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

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

// Environments holding every objective of both lists.
std::vector<std::string> envs_with(const Table& t, const std::vector<std::string>& a,
                                   const std::vector<std::string>& b) {
  std::vector<std::string> out;
  for (const auto& [env, objs] : t) {
    bool all = true;
    for (const auto* list : {&a, &b})
      for (const auto& o : *list) all = all && objs.count(o);
    if (all) out.push_back(env);
  }
  return out;
}

double average(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / v.size();
}

const char* label(const std::string& objective) {
  if (objective == "csqmi") return "CSQMI";
  if (objective == "roi_csqmi") return "ROI-CSQMI";
  if (objective == "oavi") return "OAVI";
  return objective.c_str();
}

// The second a quantity is read at: at_s, or the trial's end when later.
int second(double at_s, int end) { return std::isinf(at_s) ? end : std::min(static_cast<int>(at_s), end); }

// The value of `q` in group g (trials of `end` seconds).
double measure(Quantity q, double at_s, int end, const GroupStats& g) {
  const auto at = [&](const std::vector<double>& curve) {
    return curve[std::min<size_t>(static_cast<size_t>(second(at_s, end)), curve.size() - 1)];
  };
  switch (q) {
    case Quantity::kRoiReductionAt: return g.roi_mean.front() - at(g.roi_mean);
    case Quantity::kRoiMean: return average(g.roi_mean);
    case Quantity::kTimeInRoi: return g.time_in_roi_fraction.mean;
    case Quantity::kMapMeanReduction: return g.map_mean.front() - average(g.map_mean);
    case Quantity::kMapReductionAt: return g.map_mean.front() - at(g.map_mean);
    case Quantity::kEarlyOccludedDistance: return g.early_occluded_distance_m.mean;
    case Quantity::kPlanMs: return g.plan_ms.mean;
  }
  return NAN;
}

// How "ours" prints a value of q: decimals and unit.
struct ValueFormat {
  int decimals;
  const char* unit;
};
ValueFormat value_format(Quantity q) {
  switch (q) {
    case Quantity::kRoiMean: return {1, " bits"};
    case Quantity::kTimeInRoi: return {2, ""};
    case Quantity::kMapMeanReduction: return {0, " bits"};
    case Quantity::kEarlyOccludedDistance: return {2, " m"};
    case Quantity::kPlanMs: return {2, " ms"};
    default: return {0, ""};
  }
}

// What "ours" calls a list of q's values.
const char* plural(Quantity q) { return q == Quantity::kMapMeanReduction ? "mean reductions" : "values"; }

std::string fixed(double v, int decimals) { return fmt::format("{:.{}f}", v, decimals); }

std::string per_env(const std::vector<std::string>& envs, const std::vector<double>& v, const char* spec) {
  std::string s;
  for (size_t i = 0; i < envs.size(); ++i) s += fmt::format(fmt::runtime(std::string("{}: ") + spec + "; "), envs[i], v[i]);
  return s;
}

bool in_band(double v, const ClaimRule& r) { return v >= r.reproduced_min && v <= r.reproduced_max; }

// The rule's quantity per environment for objective o.
std::vector<double> per_env_values(const ClaimRule& r, const Table& t, const std::vector<std::string>& envs,
                                   const std::string& o, int end) {
  std::vector<double> v;
  for (const auto& e : envs) v.push_back(measure(r.quantity, r.at_s, end, *t.at(e).at(o)));
  return v;
}

void judge_band(const ClaimRule& r, const Table& t, const std::vector<std::string>& envs, int end, ClaimCheck& c) {
  const bool excess = r.comparison == Comparison::kExcessInBand;
  const std::vector<double> base = per_env_values(r, t, envs, r.others.front(), end);
  bool all_in = true, all_above = true;
  std::vector<double> first;
  for (const auto& s : r.subjects) {
    std::vector<double> ratio = per_env_values(r, t, envs, s, end);
    for (size_t i = 0; i < ratio.size(); ++i) ratio[i] = ratio[i] / std::max(base[i], 1e-9) - (excess ? 1.0 : 0.0);
    const double a = average(ratio);
    all_in = all_in && in_band(a, r);
    all_above = all_above && a > r.direction_above;
    if (excess) {
      c.ours = fmt::format("{:+.0f}%", 100 * a);
    } else {
      c.ours += fmt::format("{}{} {:.2f}x", c.ours.empty() ? "" : ", ", label(s), a);
    }
    if (first.empty()) first = ratio;
  }
  c.ours += fmt::format(" ({})", per_env(envs, first, excess ? "{:+.2f}" : "{:.2f}x"));
  c.verdict = all_in ? Verdict::kReproduced : all_above ? Verdict::kDirectionOnly : Verdict::kNotReproduced;
}

void judge_largest(const ClaimRule& r, const Table& t, const std::vector<std::string>& envs, int end, ClaimCheck& c) {
  const std::string& s = r.subjects.front();
  const std::vector<double> mine = per_env_values(r, t, envs, s, end);
  std::vector<bool> wins(envs.size(), true);
  bool on_average = true;
  std::string values = fmt::format("{} {}", label(s), fixed(average(mine), 0)), beside;
  for (const auto& o : r.others) {
    const std::vector<double> theirs = per_env_values(r, t, envs, o, end);
    for (size_t i = 0; i < envs.size(); ++i) wins[i] = wins[i] && mine[i] > theirs[i];
    on_average = on_average && average(mine) > average(theirs);
    values += fmt::format(", {} {}", label(o), fixed(average(theirs), 0));
  }
  if (r.beside) {
    for (const auto* list : {&r.subjects, &r.others}) {
      for (const auto& o : *list) {
        std::vector<double> v;
        for (const auto& e : envs) v.push_back(measure(*r.beside, kTrialEnd, end, *t.at(e).at(o)));
        beside += fmt::format("{}{} {:.0f}", beside.empty() ? "" : ", ", label(o), average(v));
      }
    }
    beside = fmt::format(" (at {} s: {})", end, beside);
  }
  const auto n_wins = std::count(wins.begin(), wins.end(), true);
  c.ours = fmt::format("{} {}{}; {} largest in {}/{} environments{}", plural(r.quantity), values,
                       value_format(r.quantity).unit, label(s), n_wins, envs.size(), beside);
  c.verdict = n_wins == static_cast<long>(envs.size()) ? Verdict::kReproduced
              : on_average                             ? Verdict::kDirectionOnly
                                                       : Verdict::kNotReproduced;
}

void judge_order(const ClaimRule& r, const Table& t, const std::vector<std::string>& envs, int end, ClaimCheck& c) {
  const std::string &s = r.subjects.front(), &o = r.others.front();
  const double a = average(per_env_values(r, t, envs, s, end)), b = average(per_env_values(r, t, envs, o, end));
  const ValueFormat f = value_format(r.quantity);
  c.ours = fmt::format("{} {}{}, {} {}{}", label(s), fixed(a, f.decimals), f.unit, label(o), fixed(b, f.decimals), f.unit);
  const bool holds = r.comparison == Comparison::kAtMost ? a <= b : r.comparison == Comparison::kBelow ? a < b : a > b;
  c.verdict = holds ? Verdict::kReproduced : Verdict::kNotReproduced;
}

void judge_spread(const ClaimRule& r, const std::vector<GroupStats>& groups, int end, ClaimCheck& c) {
  std::map<std::string, std::vector<double>> by_objective;
  for (const auto& g : groups)
    if (g.trials > 0) by_objective[g.objective].push_back(measure(r.quantity, r.at_s, end, g));
  if (by_objective.size() < 2) return;
  double lo = INFINITY, hi = -INFINITY;
  const ValueFormat f = value_format(r.quantity);
  for (const auto& [o, v] : by_objective) {
    const double m = average(v);
    lo = std::min(lo, m);
    hi = std::max(hi, m);
    c.ours += fmt::format("{} {}{}; ", o, fixed(m, f.decimals), f.unit);
  }
  c.verdict = hi <= r.reproduced_max * lo ? Verdict::kReproduced : Verdict::kNotReproduced;
}

}  // namespace

ClaimCheck check_claim(const ClaimRule& rule, const std::vector<GroupStats>& groups, double duration_s) {
  ClaimCheck c{rule.id, rule.claim, rule.paper, "", Verdict::kNotTestable};
  const int end = static_cast<int>(std::lround(duration_s));
  if (rule.comparison == Comparison::kSpreadAtMost) {
    judge_spread(rule, groups, end, c);
    return c;
  }
  const Table t = index(groups);
  const auto envs = envs_with(t, rule.subjects, rule.others);
  if (envs.empty()) return c;
  switch (rule.comparison) {
    case Comparison::kRatioInBand:
    case Comparison::kExcessInBand: judge_band(rule, t, envs, end, c); break;
    case Comparison::kLargestEverywhere: judge_largest(rule, t, envs, end, c); break;
    default: judge_order(rule, t, envs, end, c); break;
  }
  return c;
}

std::vector<ClaimCheck> check_claims(const std::vector<GroupStats>& groups, double duration_s) {
  std::vector<ClaimCheck> out;
  for (const auto& rule : claim_rules()) out.push_back(check_claim(rule, groups, duration_s));
  return out;
}

namespace {

std::string labels(const std::vector<std::string>& objectives, const char* sep) {
  std::string s;
  for (const auto& o : objectives) s += (s.empty() ? "" : sep) + std::string(label(o));
  return s;
}

std::string at_text(double at_s, double duration_s) {
  const int end = static_cast<int>(std::lround(duration_s));
  return std::isinf(at_s) || at_s >= end ? fmt::format("at the end (t = {} s)", end)
                                         : fmt::format("at t = {} s", second(at_s, end));
}

std::string quantity_text(const ClaimRule& r, double duration_s) {
  switch (r.quantity) {
    case Quantity::kRoiReductionAt: return "ROI entropy reduction H_roi(0) - H_roi(t) " + at_text(r.at_s, duration_s);
    case Quantity::kRoiMean: return "ROI entropy averaged over the trial's seconds (area under the curve / duration)";
    case Quantity::kTimeInRoi: return "fraction of the time after first entering the human's view frustum spent inside it";
    case Quantity::kMapMeanReduction:
      return "map entropy reduction averaged over the trial's seconds (H_map(0) - area under the curve / duration)";
    case Quantity::kMapReductionAt: return "map entropy reduction H_map(0) - H_map(t) " + at_text(r.at_s, duration_s);
    case Quantity::kEarlyOccludedDistance:
      return "mean distance from the human of the first 100 occluded ROI cells the robot observes";
    case Quantity::kPlanMs: return "mean planning time (over trials, of each trial's mean)";
  }
  return "?";
}

}  // namespace

RuleText describe(const ClaimRule& r, double duration_s) {
  RuleText t;
  t.quantity = quantity_text(r, duration_s);
  const std::string s = labels(r.subjects, ", "), o = labels(r.others, " and ");
  const char* avg = ", averaged over environments";
  switch (r.comparison) {
    case Comparison::kRatioInBand: {
      std::string ratios;
      for (const auto& x : r.subjects) ratios += (ratios.empty() ? "" : " and ") + fmt::format("{} / {}", label(x), o);
      t.comparison = ratios + " per environment" + avg;
      t.reproduced = fmt::format("each in [{:g}, {:g}]", r.reproduced_min, r.reproduced_max);
      t.direction = fmt::format("each > {:g}", r.direction_above);
      break;
    }
    case Comparison::kExcessInBand:
      t.comparison = fmt::format("{} / {} - 1 per environment{}", s, o, avg);
      t.reproduced = fmt::format("in [{:+g}%, {:+g}%]", 100 * r.reproduced_min, 100 * r.reproduced_max);
      t.direction = fmt::format("> {:g}%", 100 * r.direction_above);
      break;
    case Comparison::kLargestEverywhere:
      t.comparison = fmt::format("{}'s against {}", s, labels(r.others, "'s and ") + "'s");
      t.reproduced = fmt::format("{}'s largest in every environment", s);
      t.direction = fmt::format("{}'s largest on the average over environments", s);
      break;
    case Comparison::kAtMost:
    case Comparison::kBelow:
    case Comparison::kAbove: {
      const char* op = r.comparison == Comparison::kAtMost ? "<=" : r.comparison == Comparison::kBelow ? "<" : ">";
      t.comparison = fmt::format("{} against {}, each averaged over environments", s, o);
      t.reproduced = fmt::format("{} {} {}", s, op, o);
      t.direction = "(an order only)";
      break;
    }
    case Comparison::kSpreadAtMost:
      t.comparison = "largest / smallest over the objectives, each averaged over its environments";
      t.reproduced = fmt::format("<= {:g}", r.reproduced_max);
      t.direction = "(no size to miss)";
      break;
  }
  return t;
}

}  // namespace coexplore
