#pragma once
// The engine driven by live streams, with no ROS in it: what a middleware node
// (ROS 1 here, ROS 2 or another later) needs between its callbacks and the
// Explorer. It rate-limits robot frames to the mapping rate, decides when a
// plan is due and whether its inputs are complete, picks the state to plan
// from, throttles the statistics and counts every frame it could not use.
// The ROS node only converts messages and calls it.

#include <Eigen/Geometry>
#include <deque>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "coexplore/engine/explorer.h"

namespace coexplore {

/// A depth image with its camera model, its world-frame pose and its time:
/// what an Image + CameraInfo pair and a transform lookup become.
struct DepthFrame {
  double t = 0.0;  ///< s
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  DepthImage depth;  ///< metres, 0 = no return
  DepthCamera camera;
};

/// A commanded state at a time, e.g. one point of a received trajectory.
struct TimedState {
  double t = 0.0;  ///< s
  RobotState state;
};

/// Settings of the live driver besides the engine's.
struct LiveOptions {
  /// While the odometry stays within this distance (m) of the committed
  /// motion's reference, plans start from the reference (it carries the
  /// accelerations, Explorer::plan); otherwise from the odometry, at rest
  /// accelerations.
  double tracking_tolerance_m = 0.3;
  /// Statistics are published at most once per this many seconds of stream time.
  double stats_period_s = 1.0;
  /// Robot frames that come before the first human view wait for it (then go
  /// in with their own stamps, in order, as `coexplore replay` does); at most
  /// this many, the oldest dropped first (counted).
  int max_deferred_frames = 50;

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// What became of one input frame.
enum class FrameFate {
  kFused,     ///< handed to the engine
  kRejected,  ///< the engine refused it (message in FrameResult::error)
  kDeferred,  ///< a robot frame held until the first human view
};

struct FrameResult {
  FrameFate fate = FrameFate::kFused;
  FrameReport report;
  std::string error;
};

/// The stream a frame belongs to.
enum class LiveStream { kHuman, kRobot };

/// Why a frame never reached the engine.
enum class DropReason {
  kNoPose,      ///< its transform was not available in time
  kBadMessage,  ///< its messages could not be converted
};

/// The state of a robot whose camera looks along its body x axis, from the
/// camera's pose at t (and at t0 < t for the velocity; none: at rest).
RobotState state_from_camera_pose(double t, const Eigen::Isometry3d& world_from_camera,
                                  const std::optional<std::pair<double, Eigen::Isometry3d>>& earlier);

/// Centres of the grid's occupied cells, and of its ROI cells, in cell order.
std::vector<Eigen::Vector3f> occupied_cell_centres(const OccupancyGrid& grid);
std::vector<Eigen::Vector3f> roi_cell_centres(const OccupancyGrid& grid);

class LiveExplorer {
 public:
  /// Builds the engine; throws std::invalid_argument for a bad config,
  /// objective or option.
  LiveExplorer(const ExplorerConfig& config, std::string_view objective, LiveOptions options = {});

  /// A human view (marks the ROI and is fused). The first one also fuses the
  /// robot frames deferred until it. A view stamped no later than the last
  /// one taken is rejected (an unset stamp or a replayed message).
  FrameResult human_view(const DepthFrame& frame);
  /// A robot depth frame, fused (every one: the map is the one OctoMap would
  /// build from the same frames; the mapping rate is the simulator's). Until
  /// any odometry arrives, fused frames also drive the plans: one reaching the
  /// next planning time makes a plan pending from the camera's pose (its
  /// position, the heading of its optical axis, the velocity since the last
  /// fused frame). Before the first human view the frame is deferred. A frame
  /// stamped no later than the last one taken is rejected.
  FrameResult robot_frame(const DepthFrame& frame);
  /// A frame that never reached the engine: counted, and a robot frame still
  /// tells the planner that the stream has reached time t.
  void frame_dropped(LiveStream stream, double t, DropReason reason);

  /// The robot's measured state at time t. When t reaches the next planning
  /// time, a plan becomes pending (a newer state replaces a pending one).
  /// From the first odometry on, only odometry makes plans pending.
  void odometry(double t, const RobotState& measured);
  /// True when a plan is pending.
  bool plan_pending() const { return pending_.has_value(); }
  /// What the next plan waits for, in words for a log line ("no human view
  /// yet", "the next plan is due at t = 2.000 s (...)"), or "" when it is ready.
  std::string waiting_for() const;
  /// True when a pending plan has its inputs: a human view, and (after the
  /// first plan) the robot stream handled up to one mapping period before it.
  bool plan_ready() const;
  /// Makes the pending plan when it is ready, or when `force` (the caller
  /// waited long enough for the map; counted as a plan on a stale map).
  /// Returns nullopt when nothing was planned. Throws what Explorer::plan
  /// throws (a bad state); the pending plan is dropped then.
  std::optional<Plan> plan_if_due(bool force = false);

  /// The statistics (stats_json(t)) when t is in a later stats period
  /// (counted from t = 0) than the last ones returned, or more than a period
  /// before them (a restarted clock); else nullopt.
  std::optional<nlohmann::json> stats_if_due(double t);
  /// Explorer::stats() plus "t", the driver's counters under "live" and the
  /// last plan under "last_plan".
  nlohmann::json stats_json(double t) const;
  /// Writes map.bt, cells.ply and stats.json (with the driver's counters) to `dir`.
  void save(const std::filesystem::path& dir) const;
  /// Forgets every input and counter.
  void reset();

  const Explorer& explorer() const { return explorer_; }
  const LiveOptions& options() const { return options_; }

 private:
  struct Counters {
    int64_t human_fused = 0, robot_fused = 0, rejected = 0, bad_messages = 0;
    int64_t robot_deferred = 0, robot_dropped_before_view = 0;
    int64_t human_dropped_no_pose = 0, robot_dropped_no_pose = 0;
    int64_t plans = 0, plans_on_stale_map = 0, plans_from_odometry = 0;
  };
  // The reference while the robot tracks it, else the measured state.
  RobotState planning_state(double t, const RobotState& measured, bool& from_odometry) const;
  nlohmann::json counters_json() const;
  FrameResult fuse_robot(const DepthFrame& frame);

  Explorer explorer_;
  LiveOptions options_;
  Counters counters_;
  std::optional<double> robot_handled_t_, next_plan_t_, last_stats_t_, last_odometry_t_;
  std::optional<double> last_taken_t_[2];  // per LiveStream: the last frame fused or deferred
  // Rejects (counted, with the reason) a frame not later than the stream's last; else remembers its time.
  bool stamp_is_new(LiveStream stream, double t, FrameResult& r);
  bool odometry_seen_ = false;
  std::optional<DepthFrame> last_fused_;  // pose and time only (no image), for the velocity
  std::deque<DepthFrame> deferred_;       // robot frames before the first human view
  void frame_drives_plan(const DepthFrame& frame);
  struct Pending {
    double t;
    RobotState measured;
  };
  std::optional<Pending> pending_;
  nlohmann::json last_plan_ = nullptr;
};

}  // namespace coexplore
