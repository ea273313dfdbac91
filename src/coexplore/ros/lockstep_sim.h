#pragma once
// The simulator of a trial (experiments/trial.h) with the engine outside it:
// it renders the human's view and the robot's depth frames from the true
// mesh, flies the trajectories it is sent and counts collisions, step by step
// at the mapping rate. No ROS in it: coexplore_sim_node publishes what it
// renders and hands it what the exploration node answers.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "coexplore/engine/explorer_config.h"
#include "coexplore/experiments/trial_record.h"
#include "coexplore/ros/live_explorer.h"
#include "coexplore/sim/ray_scene.h"
#include "coexplore/sim/simulated_camera.h"
#include "coexplore/sim/world.h"

namespace coexplore {

/// What a simulated run is, besides the world and the engine's config.
struct LockstepSimOptions {
  double duration_s = 30.0;
  uint64_t seed = 0;
  double start_clearance = 0.2;  ///< m beyond the robot radius at the start (TrialConfig's)
  std::string objective;         ///< the exploration node's, for the summary only
};

class LockstepSim {
 public:
  /// Places the robot as run_trial does for the seed (trial_start_position).
  /// The cameras are the config's sensors, rendered exactly (no noise, no
  /// extra subsampling). Throws std::invalid_argument for a bad option or a
  /// mapping rate that is not a whole multiple of the planning rate.
  LockstepSim(World world, const ExplorerConfig& config, LockstepSimOptions options);

  /// Steps 0..steps(): step k is at time(k) = k / mapping rate.
  int64_t steps() const { return steps_; }
  double time(int64_t k) const { return static_cast<double>(k) / rate_; }
  /// True when a plan is made at step k (every planning period, the last step included).
  bool plan_step(int64_t k) const { return k % plan_every_ == 0; }

  const World& world() const { return world_; }
  const RobotState& state() const { return state_; }
  /// The robot camera's world-from-camera pose at the current state.
  Eigen::Isometry3d robot_camera_pose() const;
  /// The human's one view, at t = 0.
  DepthFrame human_view() const;
  /// The robot's depth frame at step k from the current state.
  DepthFrame robot_frame(int64_t k) const;

  /// Flies from step k to k + 1 along `plan` (the states of the last plan):
  /// the state at time(k + 1); past its end the plan's last pose at rest.
  /// Counts a collision when the robot sphere touches the true mesh.
  void fly(int64_t k, std::span<const TimedState> plan);
  /// Keeps the exploration node's statistics (LiveExplorer::stats_json) at
  /// whole seconds: one time-series row each.
  void record_stats(const nlohmann::json& stats);
  /// The statistics recorded at time t, if any.
  const nlohmann::json* stats_at(double t) const;

  int64_t collisions() const { return collisions_; }
  double distance_m() const { return distance_; }
  /// Robot positions at every step so far.
  const std::vector<Eigen::Vector3f>& trajectory() const { return trajectory_; }
  /// The run as a trial summary (entropies from the recorded statistics).
  TrialSummary summary() const;
  /// Writes dir/timeseries.csv, trajectory.ply and summary.json, as a trial folder.
  void write_outputs(const std::filesystem::path& dir) const;

 private:
  World world_;
  ExplorerConfig config_;
  LockstepSimOptions options_;
  RayScene scene_;
  SimulatedCamera human_cam_, robot_cam_;
  int rate_ = 0, plan_every_ = 0;
  int64_t steps_ = 0;
  RobotState state_;
  std::vector<RobotState> states_;  // per step
  std::vector<Eigen::Vector3f> trajectory_;
  std::vector<nlohmann::json> seconds_;  // stats per whole second (null = not received)
  int64_t collisions_ = 0;
  double distance_ = 0.0;
};

}  // namespace coexplore
