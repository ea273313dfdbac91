#include "coexplore/experiments/aggregate.h"
#include "coexplore/experiments/trial_metrics.h"

#include <cmath>
#include <fmt/format.h>

#include "coexplore/base/atomic_file.h"

namespace coexplore {
namespace fs = std::filesystem;

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd m;
  m.n = v.size();
  if (v.empty()) return m;
  for (double x : v) m.mean += x;
  m.mean /= v.size();
  if (v.size() > 1) {
    double s = 0;
    for (double x : v) s += (x - m.mean) * (x - m.mean);
    m.std = std::sqrt(s / (v.size() - 1));
  }
  return m;
}

std::vector<TrialData> load_trials(const fs::path& dir, const StudyPlan& plan) {
  std::vector<TrialData> out;
  for (const auto& key : plan.trials()) {
    const fs::path tdir = dir / "trials" / key.relative_dir();
    auto s = read_finished_trial(tdir);
    if (!s) continue;
    out.push_back({*s, read_timeseries_csv(tdir / "timeseries.csv")});
  }
  return out;
}

namespace {

// The row at second t (series rows are one per second from 0), else the last.
const TimeSeriesRow& row_at(const std::vector<TimeSeriesRow>& s, int t) {
  return s[std::min<size_t>(static_cast<size_t>(std::max(t, 0)), s.size() - 1)];
}

}  // namespace

std::vector<GroupStats> aggregate(const std::vector<TrialData>& trials, const StudyPlan& plan) {
  std::vector<GroupStats> groups;
  for (const auto& env : plan.environments) {
    for (const auto& obj : plan.objectives) {
      GroupStats g;
      g.env = env;
      g.objective = obj;
      std::vector<const TrialData*> mine;
      for (const auto& t : trials)
        if (t.summary.env == env && t.summary.objective == obj && !t.series.empty()) mine.push_back(&t);
      g.trials = mine.size();
      if (mine.empty()) {
        groups.push_back(std::move(g));
        continue;
      }
      auto collect = [&](auto f) {
        std::vector<double> v;
        for (const auto* t : mine) v.push_back(f(*t));
        return mean_std(v);
      };
      for (int sec : {60, 120, 300, 600}) {
        if (sec > plan.duration_s + 1e-9) continue;
        g.roi_entropy_at[sec] = collect([&](const TrialData& t) { return row_at(t.series, sec).roi_entropy; });
        g.map_entropy_at[sec] = collect([&](const TrialData& t) { return row_at(t.series, sec).map_entropy; });
      }
      g.roi_entropy_initial = collect([](const TrialData& t) { return t.summary.roi_entropy_initial; });
      g.map_entropy_initial = collect([](const TrialData& t) { return t.summary.map_entropy_initial; });
      std::vector<double> halves;
      for (const auto* t : mine)
        if (t->summary.roi_half_time_s >= 0) halves.push_back(t->summary.roi_half_time_s);
      g.roi_half_time_s = mean_std(halves);
      g.roi_halved = halves.size();
      std::vector<double> t90;
      for (const auto* t : mine) {
        std::vector<double> secs, bits;
        for (const TimeSeriesRow& r : t->series) {
          secs.push_back(r.t);
          bits.push_back(r.roi_entropy);
        }
        const double s90 = time_to_reduction_fraction(secs, bits, 0.9);
        if (s90 >= 0) t90.push_back(s90);
      }
      g.roi_t90_s = mean_std(t90);
      g.map_entropy_reduction = collect(
          [](const TrialData& t) { return t.summary.map_entropy_initial - t.summary.map_entropy_final; });
      g.roi_entropy_reduction = collect(
          [](const TrialData& t) { return t.summary.roi_entropy_initial - t.summary.roi_entropy_final; });
      g.plan_ms = collect([](const TrialData& t) { return t.summary.plan_ms_mean; });
      g.time_in_roi_fraction = collect([](const TrialData& t) { return t.summary.time_in_roi_fraction; });
      std::vector<double> early;
      for (const auto* t : mine)
        if (t->summary.early_occluded_distance_m >= 0) early.push_back(t->summary.early_occluded_distance_m);
      g.early_occluded_distance_m = mean_std(early);
      g.distance_m = collect([](const TrialData& t) { return t.summary.distance_m; });
      for (const auto* t : mine) g.collisions += t->summary.collisions;
      size_t len = mine.front()->series.size();
      for (const auto* t : mine) len = std::min(len, t->series.size());
      for (size_t k = 0; k < len; ++k) {
        std::vector<double> roi, map;
        for (const auto* t : mine) {
          roi.push_back(t->series[k].roi_entropy);
          map.push_back(t->series[k].map_entropy);
        }
        const MeanStd r = mean_std(roi), m = mean_std(map);
        g.t.push_back(mine.front()->series[k].t);
        g.roi_mean.push_back(r.mean);
        g.roi_std.push_back(r.std);
        g.map_mean.push_back(m.mean);
        g.map_std.push_back(m.std);
      }
      groups.push_back(std::move(g));
    }
  }
  return groups;
}

nlohmann::json to_json(const GroupStats& g) {
  auto ms = [](const MeanStd& m) { return nlohmann::json{{"mean", m.mean}, {"std", m.std}, {"n", m.n}}; };
  nlohmann::json roi_at = nlohmann::json::object(), map_at = nlohmann::json::object();
  for (const auto& [sec, m] : g.roi_entropy_at) roi_at[std::to_string(sec)] = ms(m);
  for (const auto& [sec, m] : g.map_entropy_at) map_at[std::to_string(sec)] = ms(m);
  return {{"env", g.env},
          {"objective", g.objective},
          {"trials", g.trials},
          {"roi_entropy_initial", ms(g.roi_entropy_initial)},
          {"map_entropy_initial", ms(g.map_entropy_initial)},
          {"roi_entropy_at_s", roi_at},
          {"map_entropy_at_s", map_at},
          {"roi_half_time_s", ms(g.roi_half_time_s)},
          {"roi_t90_s", ms(g.roi_t90_s)},
          {"roi_halved_trials", g.roi_halved},
          {"map_entropy_reduction_bits", ms(g.map_entropy_reduction)},
          {"roi_entropy_reduction_bits", ms(g.roi_entropy_reduction)},
          {"plan_ms", ms(g.plan_ms)},
          {"time_in_roi_fraction", ms(g.time_in_roi_fraction)},
          {"early_occluded_distance_m", ms(g.early_occluded_distance_m)},
          {"distance_m", ms(g.distance_m)},
          {"collisions", g.collisions}};
}

std::string trials_csv_row(const TrialSummary& s) {
  return fmt::format("{},{},{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.4f},{:.4f},{:.4f},{:.4f},{},{:.4f},{},{:.3f}",
                     s.env, s.objective, s.seed, s.duration_s, s.collisions, s.roi_entropy_initial,
                     s.roi_entropy_final, s.map_entropy_initial, s.map_entropy_final, s.plan_ms_mean, s.plan_ms_std,
                     s.distance_m, s.time_in_roi_fraction, s.roi_half_time_s, s.early_occluded_distance_m,
                     s.fallbacks, s.wall_s);
}

void write_aggregates(const fs::path& dir, const std::vector<TrialData>& trials,
                      const std::vector<GroupStats>& groups) {
  std::string csv = std::string(kTrialsCsvHeader) + "\n";
  for (const auto& t : trials) csv += trials_csv_row(t.summary) + "\n";
  std::string curves = "env,objective,t,roi_mean,roi_std,map_mean,map_std\n";
  nlohmann::json summary = nlohmann::json::array();
  for (const auto& g : groups) {
    summary.push_back(to_json(g));
    for (size_t k = 0; k < g.t.size(); ++k) {
      curves += fmt::format("{},{},{},{:.4f},{:.4f},{:.4f},{:.4f}\n", g.env, g.objective, g.t[k], g.roi_mean[k],
                            g.roi_std[k], g.map_mean[k], g.map_std[k]);
    }
  }
  AtomicFileSet files;
  files.stage(dir / "trials.csv", [&](std::ostream& o) { o << csv; });
  files.stage(dir / "curves.csv", [&](std::ostream& o) { o << curves; });
  files.stage(dir / "summary.json", [&](std::ostream& o) { o << nlohmann::json{{"groups", summary}}.dump(2) << "\n"; });
  files.commit();
}

}  // namespace coexplore
