#pragma once
// One simulated trial (paper §IV-A, METHOD.md §9): the simulator feeds the
// engine the human's single view, then the robot's frames at the mapping
// rate, and flies the engine's plans, in simulated time, for the duration.

#include <filesystem>
#include <string>

#include "coexplore/engine/explorer_config.h"
#include "coexplore/io/config.h"
#include "coexplore/objective/params.h"
#include "coexplore/planning/planner.h"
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

  TrialConfig();
  /// Table I hardware settings (arena): 0.2 m cells, robot 2 m, human 6 m at
  /// 30%, 15 primitives at 0.40 m/s, 120 s.
  static TrialConfig PaperHw();
  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
  /// The engine's settings for a trial in `world` (its box, and its
  /// resolution unless `resolution` is set).
  ExplorerConfig explorer_config(const World& world) const;
};

/// A finished trial in memory; write_trial_outputs puts it on disk.
struct TrialOutcome {
  TrialSummary summary;
  std::vector<TimeSeriesRow> series;
  std::vector<Eigen::Vector3f> trajectory;  ///< robot positions at every mapping step
  std::unique_ptr<OccupancyGrid> map;       ///< the final map
};

/// Runs one trial. Deterministic for a given (world, objective, seed, config):
/// the robot's start and any sensor noise derive from `seed` only.
TrialOutcome run_trial(const World& world, const std::string& objective, uint64_t seed,
                       const TrialConfig& config);

/// The robot's start position run_trial draws for `seed` (sample_robot_start
/// with the robot radius plus start_clearance, on the trial's start stream),
/// for a simulator that runs the same trial outside run_trial.
Eigen::Vector3d trial_start_position(const World& world, const RayScene& scene, uint64_t seed,
                                     const TrialConfig& config);

/// Writes dir/timeseries.csv, map.bt, map.ply (occupied cell centres) and
/// trajectory.ply, each atomically. summary.json is left to the caller (it
/// marks the trial finished).
void write_trial_outputs(const TrialOutcome& outcome, const std::filesystem::path& dir);

}  // namespace coexplore
