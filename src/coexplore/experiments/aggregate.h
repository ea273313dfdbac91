#pragma once
// Turns a study's finished trials into per-(environment, objective) statistics:
// the numbers the paper's figure 5, Table II and text report.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coexplore/experiments/study_plan.h"
#include "coexplore/experiments/trial_record.h"

namespace coexplore {

/// A finished trial: summary plus time series.
struct TrialData {
  TrialSummary summary;
  std::vector<TimeSeriesRow> series;
};

struct MeanStd {
  double mean = 0, std = 0;  ///< sample mean and standard deviation (n - 1; 0 for n = 1)
  size_t n = 0;
};
MeanStd mean_std(const std::vector<double>& v);

/// Statistics of one environment x objective cell of the study.
struct GroupStats {
  std::string env, objective;
  size_t trials = 0;
  std::map<int, MeanStd> roi_entropy_at, map_entropy_at;  ///< keyed by second (60, 120, 300, 600)
  MeanStd roi_entropy_initial, map_entropy_initial;
  MeanStd roi_half_time_s;            ///< over trials that halved it
  size_t roi_halved = 0;              ///< trials that halved their ROI entropy
  MeanStd roi_t90_s;                  ///< time to 90% of the trial's final ROI reduction, over trials that reduced it
  MeanStd map_entropy_reduction;      ///< initial - final, bits
  MeanStd roi_entropy_reduction;      ///< initial - final, bits
  MeanStd plan_ms;                    ///< of the trials' means
  MeanStd time_in_roi_fraction, early_occluded_distance_m, distance_m;
  int64_t collisions = 0;
  /// Per second: mean and std of ROI / map entropy over the trials.
  std::vector<double> t, roi_mean, roi_std, map_mean, map_std;
};

/// Loads every finished trial of `plan` found under dir/trials.
std::vector<TrialData> load_trials(const std::filesystem::path& dir, const StudyPlan& plan);
/// Groups and summarises, in plan order (environment-major).
std::vector<GroupStats> aggregate(const std::vector<TrialData>& trials, const StudyPlan& plan);
nlohmann::json to_json(const GroupStats& g);

/// The header of trials.csv, and one trial's row (no trailing newline).
inline constexpr const char* kTrialsCsvHeader =
    "env,objective,seed,duration_s,collisions,roi_entropy_initial,roi_entropy_final,"
    "map_entropy_initial,map_entropy_final,plan_ms_mean,plan_ms_std,distance_m,"
    "time_in_roi_fraction,roi_half_time_s,early_occluded_distance_m,fallbacks,wall_s";
std::string trials_csv_row(const TrialSummary& summary);

/// Writes trials.csv, curves.csv (per-second means/stds) and summary.json.
void write_aggregates(const std::filesystem::path& dir, const std::vector<TrialData>& trials,
                      const std::vector<GroupStats>& groups);

}  // namespace coexplore
