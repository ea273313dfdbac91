#pragma once
// What one trial leaves behind: its per-second time series and its summary,
// and how both are written to and read from a trial folder.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace coexplore {

/// One row of timeseries.csv: the state at simulated second t.
struct TimeSeriesRow {
  double t = 0;
  double roi_entropy = 0;
  double map_entropy = 0;
  double x = 0, y = 0, z = 0, yaw = 0;
  double plan_ms = 0;  ///< planning time of the decision made at t (0 when none)
};

/// One row of plans.csv: one planning step.
struct PlanRow {
  double t = 0;
  double x = 0, y = 0, z = 0, yaw = 0;  ///< the state planned from
  int chosen = -1;                      ///< the primitive's index in the library; -1: a fallback or no plan
  std::string outcome;                  ///< PlanOutcome's name, or why no plan was made
  double score = 0;                     ///< the chosen primitive's score (NaN when not scored)
  double plan_ms = 0;
};

/// The CSV header of plans.csv (trials and replays).
inline constexpr const char* kPlansHeader = "t,x,y,z,yaw,chosen,outcome,score,plan_ms";
/// plans.csv's text: stamps and the state at full precision, so that two
/// runs can be compared plan by plan.
std::string plans_csv(const std::vector<PlanRow>& rows);

/// summary.json of one trial. Fields a study aggregates; `extra` keeps any
/// further keys so that reading and writing round-trips.
struct TrialSummary {
  std::string env, objective;
  uint64_t seed = 0;
  double duration_s = 0;
  int64_t collisions = 0;
  double roi_entropy_initial = 0, roi_entropy_final = 0;
  double map_entropy_initial = 0, map_entropy_final = 0;
  double plan_ms_mean = 0, plan_ms_std = 0;
  double distance_m = 0;
  /// Fraction of the seconds after the robot first entered the ROI region
  /// (the human's view frustum) that it spent inside it; 0 if it never entered.
  double time_in_roi_fraction = 0;
  /// First second at which ROI entropy fell to half its initial value (-1: never).
  double roi_half_time_s = -1;
  /// Mean distance from the human of the first 100 occluded ROI cells (unknown
  /// after the human's scan) the robot observed (-1: none observed).
  double early_occluded_distance_m = -1;
  int64_t fallbacks = 0;   ///< planning steps that took a fallback (turn/hover)
  double wall_s = 0;       ///< wall time of the trial
  std::string fingerprint; ///< the study configuration it was run with
  nlohmann::json extra = nlohmann::json::object();
};

nlohmann::json to_json(const TrialSummary& s);
/// Throws std::invalid_argument naming a missing or mistyped key.
TrialSummary summary_from_json(const nlohmann::json& j);

/// The CSV header of timeseries.csv.
inline constexpr const char* kTimeSeriesHeader = "t,roi_entropy,map_entropy,x,y,z,yaw,plan_ms";
std::string timeseries_csv(const std::vector<TimeSeriesRow>& rows);
/// Throws std::runtime_error naming the file and line on a malformed file.
std::vector<TimeSeriesRow> read_timeseries_csv(const std::filesystem::path& path);

/// A finished trial folder holds summary.json (written last); returns it, or
/// nullopt when the folder holds no complete trial.
std::optional<TrialSummary> read_finished_trial(const std::filesystem::path& dir);

}  // namespace coexplore
