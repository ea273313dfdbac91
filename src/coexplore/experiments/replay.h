#pragma once
// `coexplore replay`: recorded frames streamed through the engine. Human
// frames are views (each marks its frustum as ROI, and is fused); robot
// frames are fused; the engine plans at the planning rate from the robot's
// recorded state. Events are taken in time order; at one stamp, human views
// come first, then robot frames that waited for the first view, then the
// plan, then the time-series row, then the robot frame (as in a trial, which
// plans before it takes the frame). Robot frames older than the first human
// view are fused right after it (the engine needs an ROI first), with their
// own stamps and before the first plan: every frame is fused.
//
// Plans and rows are generated as the replay goes, never listed: plans at the
// planning rate (or at the stamps of a recording's robot/plans.txt), rows
// every second, both skipping the stretches where the robot has no pose (a
// gap in its pose stream) arithmetically and counting them. A span that
// would need far more plans and rows than the recording holds lines (stamps
// in nanoseconds) is refused.
//
// The frames come from a ReplayInput: two TUM-layout sequences
// (sequence_replay_input) or any other source (a ROS bag: ros/bag_replay.h).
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
// section's camera, or the robot recording's when the section names none.

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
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
  /// The robot section names no camera: the objective takes the robot recording's.
  bool objective_camera_from_sequence = false;
};

/// Reads a replay config (strict keys; errors name the file, section and key).
ReplayConfig load_replay_config(const std::filesystem::path& path);

/// Where a replay's planning state came from.
enum class StateSource {
  kStateFile,      ///< state.txt's sample at the plan time
  kPoses,          ///< the pose, velocities from samples on both sides of t
  kPosesOneSided,  ///< the pose, velocities from two samples on one side (a stream end or a dropout)
  kPosesAtRest,    ///< the pose, no sample near enough for a velocity: at rest
};

/// A replay's planning state and its source.
struct ReplayState {
  RobotState state;
  StateSource source = StateSource::kPoses;
};

/// The robot's state at time t from its recording: state.txt's sample at t
/// when the sequence has one there (within 1 us), otherwise the interpolated
/// pose (position; yaw of the optical axis) with velocities from the
/// neighbouring pose samples (forward speed along the heading, vertical
/// speed, yaw rate; accelerations 0), never across a dropout
/// (PoseStream::neighbours). nullopt when the pose stream has no pose at t.
std::optional<ReplayState> recorded_robot_state(const PoseStream& poses, const std::vector<StampedState>& states,
                                                double t, double max_pose_gap);

/// A recorded frame with its pose.
struct ReplayFrame {
  StampedPose pose;  ///< world-from-camera at the frame's stamp (pose.t)
  int64_t line = 0;  ///< where its source lists it (depth.txt's line, the topic's message), for messages
  size_t key = 0;    ///< the source's own index of the frame
};

/// A recorded frame's image and the camera model it is read with.
struct ReplayImage {
  DepthImage depth;
  DepthCamera camera;
};

/// One camera's recorded frames as a replay takes them.
struct ReplayStream {
  std::string source;               ///< names the frames in messages ("SEQ/depth.txt", "FILE.bag:/topic")
  std::vector<ReplayFrame> frames;  ///< the frames that have a pose, stamps not decreasing
  int64_t total = 0;                ///< frames the source holds, with a pose or without
  nlohmann::json skipped = nlohmann::json::object();  ///< frames without a pose by reason: {"skipped_...": n}
  /// The image of one of `frames`; throws std::runtime_error naming it.
  std::function<ReplayImage(const ReplayFrame&)> read;
};

/// What a replay reads: both cameras' frames and what the robot's planning
/// states come from.
struct ReplayInput {
  ReplayStream human, robot;
  PoseStream robot_poses;                   ///< the robot camera's pose samples
  std::vector<StampedState> robot_states;   ///< a recording's state.txt (none: empty)
  std::optional<std::vector<double>> plan_stamps;  ///< a recording's plans.txt: plan exactly then
  std::optional<DepthCamera> robot_camera;  ///< the robot's camera, for an objective the config leaves open
};

/// "2 outside_poses, 1 pose_gap": the non-zero "skipped_..." counts of a
/// stream's counts ("" when none).
std::string skipped_summary(const nlohmann::json& counts);

/// Two sequences as a replay's input: the frames with a pose (the others
/// counted as skipped_outside_poses and skipped_pose_gap), robot/state.txt
/// and robot/plans.txt when present. Images are read when the replay needs
/// them, so both sequences must outlive the input.
ReplayInput sequence_replay_input(const ReplayConfig& config, const Sequence& human, const Sequence& robot);

/// A finished replay in memory.
struct ReplayResult {
  std::unique_ptr<Explorer> explorer;
  std::vector<PlanRow> plans;
  std::vector<TimeSeriesRow> series;
  nlohmann::json counts;  ///< frames fused and skipped, plans made and skipped

  /// The engine's stats plus `counts` under "replay".
  nlohmann::json stats() const;
};

/// Reports progress: events done of the total, and the replay's time.
using ReplayProgress = std::function<void(size_t done, size_t total, double t)>;

/// When a long replay reports progress: once per `period` of wall time, the
/// first after one period (a short replay stays quiet), however many events
/// there are and however long each takes.
class ProgressThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  explicit ProgressThrottle(Clock::duration period = std::chrono::seconds(10), Clock::time_point start = Clock::now())
      : period_(period), next_(start + period) {}
  /// True when a line is due at `now`; the next is then due a period later.
  bool due(Clock::time_point now = Clock::now()) {
    if (now < next_) return false;
    next_ = now + period_;
    return true;
  }

 private:
  Clock::duration period_;
  Clock::time_point next_;
};

/// Replays `input` through an Explorer built from `config`. Frames whose
/// camera lies outside the grid are skipped and counted
/// (skipped_outside_grid). Throws std::runtime_error naming the source and
/// frame on bad input: no usable frame in a stream, a first view after the
/// robot's last frame, an implausible time span, an unreadable image.
ReplayResult run_replay(const ReplayConfig& config, const ReplayInput& input, const ReplayProgress& progress = {});
/// run_replay of sequence_replay_input(config, human, robot).
ReplayResult run_replay(const ReplayConfig& config, const Sequence& human, const Sequence& robot,
                        const ReplayProgress& progress = {});

/// Writes dir/plans.csv, timeseries.csv, map.bt, cells.ply and stats.json,
/// all or none.
void write_replay_outputs(const ReplayResult& result, const std::filesystem::path& dir);

}  // namespace coexplore
