#pragma once
// One simulated trial (paper §IV-A, METHOD.md §9): the simulator feeds the
// engine the human's single view, then the robot's frames at the mapping
// rate, and flies the engine's plans, in simulated time, for the duration.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "coexplore/engine/explorer_config.h"
#include "coexplore/io/config.h"
#include "coexplore/objective/params.h"
#include "coexplore/planning/planner.h"
#include "coexplore/sim/human_path.h"
#include "coexplore/sim/simulated_camera.h"
#include "coexplore/sim/world.h"
#include "coexplore/experiments/trial_record.h"

namespace coexplore {

/// Everything a trial is configured with, besides environment, objective and seed.
struct TrialConfig {
  /// Grid resolution (m); 0 = the world's suggestion.
  double resolution = 0.0;
  double duration_s = 600.0;
  /// The robot sensor (Table I: D455, 5 m, 2x); in simulation a pixel with no
  /// return clears free space to max range, as a real depth camera's zero reads.
  SensorConfig robot;
  HumanSensorConfig human;
  /// Simulated-camera options of each sensor (noise, extra ray subsampling).
  SimCameraOptions robot_sim, human_sim;
  ObjectiveParams objective;
  PlannerConfig planner = PlannerConfig::PaperSim();
  /// Extra clearance (m) beyond the robot radius required at the start position.
  double start_clearance = 0.2;
  /// Keep eq. 1's distance update when the objective never reads the distance
  /// (CSQMI, ROI-CSQMI). Off by default: skipping it changes no score, no
  /// motion and no output but the timings.
  bool always_update_distance = false;
  /// The human's walk by environment name; "" applies to every environment
  /// without its own. None: the human stands at the world's pose.
  std::map<std::string, HumanWalk> human_walks;
  /// Seconds between the human's views; 0: the paper's single view at t = 0.
  /// Each view marks its frustum as ROI too (the ROI is their union).
  double human_view_interval_s = 0.0;

  TrialConfig();
  /// The walk of the human in environment `env` (empty when none).
  const HumanWalk& walk_for(const std::string& env) const;
  /// Table I hardware settings (arena): 0.2 m cells, robot 2 m, human 6 m at
  /// 30%, 15 primitives at 0.40 m/s, 120 s.
  static TrialConfig PaperHw();
  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
  /// What is wrong with human_view_interval_s ("must be 0 (a single view) or
  /// ..."), or "" when the loop can run it: 0, or at least one mapping period.
  std::string view_interval_problem() const;
  /// The engine's settings for a trial in `world` (its box, and its
  /// resolution unless `resolution` is set).
  ExplorerConfig explorer_config(const World& world) const;
};

/// A finished trial in memory; write_trial_outputs puts it on disk.
struct TrialOutcome {
  TrialSummary summary;
  std::vector<TimeSeriesRow> series;
  std::vector<PlanRow> plans;
  std::vector<Eigen::Vector3f> trajectory;  ///< robot positions at every mapping step
  std::unique_ptr<OccupancyGrid> map;       ///< the final map
  nlohmann::json stats;                     ///< the engine's stats() at the end (Explorer::stats)
};

/// The seed of one of a trial's random streams: stream 1 draws the robot's
/// start, 2 the human view's sensor noise, 1000 + k the noise of robot frame k.
/// A client repeating a trial's loop step by step draws from the same streams.
uint64_t trial_stream_seed(uint64_t seed, uint64_t stream);

/// Runs one trial. Deterministic for a given (world, objective, seed, config):
/// the robot's start and any sensor noise derive from `seed` only. With a
/// `record_dir`, the trial's frames are recorded there (trial_recording.h;
/// it needs robot_sim.extra_downsample 1) and the trial fuses the recorded
/// images.
TrialOutcome run_trial(const World& world, const std::string& objective, uint64_t seed,
                       const TrialConfig& config, const std::filesystem::path& record_dir = {});

/// The robot's start position run_trial draws for `seed` (sample_robot_start
/// with the robot radius plus start_clearance, on the trial's start stream),
/// for a simulator that runs the same trial outside run_trial.
Eigen::Vector3d trial_start_position(const World& world, const RayScene& scene, uint64_t seed,
                                     const TrialConfig& config);

/// Writes dir/timeseries.csv, plans.csv, map.bt, map.ply (occupied cell
/// centres) and trajectory.ply, each atomically. summary.json is left to the caller (it
/// marks the trial finished).
void write_trial_outputs(const TrialOutcome& outcome, const std::filesystem::path& dir);

}  // namespace coexplore
