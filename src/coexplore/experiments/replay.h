#pragma once
// `coexplore replay`: recorded sequences (io/sequence.h) streamed through the
// engine. Human frames are views (each marks its frustum as ROI, and is
// fused); robot frames are fused; the engine plans at the planning rate from
// the robot's recorded state. Events are taken in time order; at one stamp,
// human views come first, then the plan, then the time-series row, then the
// robot frame (as in a trial, which plans before it takes the frame). Robot
// frames older than the first human view are fused right after it (the
// engine needs an ROI first), with their own stamps: every frame is fused.
//
// The config is that of `coexplore map` (grid, human, robot) plus optional
// objective and planning sections and a replay section:
//
//   replay:
//     objective: oavi      # csqmi, roi_csqmi or oavi (--objective overrides)
//     max_pose_gap: 0.05   # s: a frame farther than this from a pose sample is skipped
//
// Each sequence's images are read with its camera.yaml's intrinsics and the
// config section's ranges, downsampling and no-return policy (downsample 1
// and min_range 0 integrate every pixel). The objective models the robot
// section's camera, or the robot sequence's when the section names none.

#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coexplore/engine/explorer.h"
#include "coexplore/experiments/trial_record.h"
#include "coexplore/experiments/trial_recording.h"
#include "coexplore/io/sequence.h"

namespace coexplore {

struct ReplayConfig {
  ExplorerConfig engine;
  std::string objective = "oavi";
  double max_pose_gap = 0.05;
  /// The robot section names no camera: the objective takes the robot sequence's.
  bool objective_camera_from_sequence = false;
};

/// Reads a replay config (strict keys; errors name the file, section and key).
ReplayConfig load_replay_config(const std::filesystem::path& path);

/// The robot's state at time t from its recording: state.txt's sample at t
/// when the sequence has one there (within 1 us), otherwise the interpolated
/// pose (position; yaw of the optical axis) with velocities from the
/// neighbouring pose samples (forward speed along the heading, vertical
/// speed, yaw rate; accelerations 0). nullopt when the pose stream has no pose at t.
std::optional<RobotState> recorded_robot_state(const PoseStream& poses, const std::vector<StampedState>& states,
                                               double t, double max_pose_gap);

/// A finished replay in memory.
struct ReplayResult {
  std::unique_ptr<Explorer> explorer;
  std::vector<PlanRow> plans;
  std::vector<TimeSeriesRow> series;
  nlohmann::json counts;  ///< frames fused and skipped, plans made and skipped

  /// The engine's stats plus `counts` under "replay".
  nlohmann::json stats() const;
};

/// Reports progress: events done of the total.
using ReplayProgress = std::function<void(size_t done, size_t total)>;

/// Replays `human` and `robot` through an Explorer built from `config`.
/// Checks everything it can before fusing anything (every usable frame's
/// pose inside the grid); throws std::runtime_error naming the sequence file
/// and line, or the frame, on bad input.
ReplayResult run_replay(const ReplayConfig& config, const Sequence& human, const Sequence& robot,
                        const ReplayProgress& progress = {});

/// Writes dir/plans.csv, timeseries.csv, map.bt, cells.ply and stats.json,
/// all or none.
void write_replay_outputs(const ReplayResult& result, const std::filesystem::path& dir);

}  // namespace coexplore
