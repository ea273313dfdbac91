#pragma once
// The exploration engine: the one loop every client drives. A client feeds it
// the human's views and the robot's depth frames, with world-frame poses and
// timestamps, and asks it for the next motion (METHOD.md §8). The simulator,
// `coexplore map`, and any robot, recording or binding are clients.
//
// Threads: the const members (map(), stats(), roi_contains(), committed(),
// reference_state(), config()) may be called from several threads at once,
// but not while a non-const member runs; calls that change the engine
// (add_human_view, add_robot_frame, plan, reset) must be serialised by the
// caller (a ROS node holds one mutex around them). plan() runs on the
// calling thread.
//
// Time: each stream (human views, robot frames, plans) must not go back in
// time, but the streams are independent, so a depth frame stamped just before
// the last plan (sensor latency) is still fused.

#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "coexplore/engine/explorer_config.h"
#include "coexplore/map/occupancy_grid.h"
#include "coexplore/map/roi_frustum.h"
#include "coexplore/map/scan_integrator.h"
#include "coexplore/objective/objective.h"
#include "coexplore/planning/planner.h"
#include "coexplore/sensor/depth_camera.h"

namespace coexplore {

/// Throws std::invalid_argument, the message starting with `call`, unless
/// `pose` is finite and its rotation block is a rotation (R^T R = I and
/// det R = 1 within 1e-3, the tolerance of recorded quaternions). Every pose
/// the engine takes is checked so; bindings check theirs the same way.
void check_rigid_pose(const Eigen::Isometry3d& pose, const char* call);

/// The frame a frame's points are expressed in.
enum class PointFrame {
  kCamera,  ///< the sensor's optical frame (z forward, x right, y down)
  kWorld,   ///< the world frame of the map
};

/// What fusing one frame did.
struct FrameReport {
  int64_t points = 0;      ///< points handed to the integrator
  int64_t roi_marked = 0;  ///< cells this view newly marked as ROI (human views only)
  ScanReport scan;
};

/// One sample of a planned trajectory.
struct TrajectorySample {
  double t = 0.0;                                     ///< s, absolute (plan time + offset)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world frame
  double yaw = 0.0;                                   ///< rad about world z
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< world frame, m/s
};

/// The answer of one plan() call.
struct Plan {
  double t = 0.0;  ///< the plan's time stamp: the chosen primitive starts here
  /// Every candidate with its check and score, the chosen index, the outcome
  /// and the planning time (PlanResult's own documentation).
  PlanResult result;
  /// Index of the chosen primitive in the planner's forward library, or -1 for
  /// a fallback (turn in place, hover).
  int library_index = -1;
  /// The chosen primitive sampled at the mapping period over its whole
  /// duration, from t.
  std::vector<TrajectorySample> trajectory;

  const MotionPrimitive& chosen() const { return result.chosen_primitive(); }
  PlanOutcome outcome() const { return result.outcome; }
  double score() const { return result.chosen_score(); }
  double planning_ms() const { return result.planning_ms; }
};

/// The shared map, the ROI, the integrator, the objective, the planner and the
/// motion the robot is committed to, behind one small API.
class Explorer {
 public:
  /// Builds the engine for `objective` ("csqmi", "roi_csqmi" or "oavi").
  /// Throws std::invalid_argument naming the bad value for an invalid config
  /// or an unknown objective name.
  Explorer(const ExplorerConfig& config, std::string_view objective);
  ~Explorer();
  Explorer(const Explorer&) = delete;
  Explorer& operator=(const Explorer&) = delete;

  /// A human view at time t: marks the ROI (the central fov_fraction of the
  /// view's frustum out to the human camera's range, METHOD.md §2) and fuses
  /// the scan. May be called more than once: the ROI is then the union of the
  /// views' frusta. `points` are in `frame`; points beyond the camera's range
  /// are no-return rays that only clear space.
  FrameReport add_human_view(double t, const Eigen::Isometry3d& world_from_camera,
                             std::span<const Eigen::Vector3f> points, PointFrame frame = PointFrame::kCamera);
  /// The same from a depth image of `camera` (metres; 0 = no return, handled
  /// by the human sensor's no-return policy). The ROI uses this camera's
  /// intrinsics; its max range must be the configured human sensor's.
  FrameReport add_human_view(double t, const Eigen::Isometry3d& world_from_camera, const DepthImage& depth,
                             const DepthCamera& camera);
  /// A robot depth frame at time t, fused into the map. Requires a human view first.
  FrameReport add_robot_frame(double t, const Eigen::Isometry3d& world_from_camera,
                              std::span<const Eigen::Vector3f> points, PointFrame frame = PointFrame::kCamera);
  /// The same from a depth image of `camera`, whose max range must be the
  /// configured robot sensor's.
  FrameReport add_robot_frame(double t, const Eigen::Isometry3d& world_from_camera, const DepthImage& depth,
                              const DepthCamera& camera);

  /// Chooses the next motion from `state` at time t (METHOD.md §8) and commits
  /// to it. Requires a human view first; `state` must be finite and inside the
  /// map. Pass reference_state(t) while flying a plan: it carries the
  /// accelerations the next primitive starts from. Replan within the chosen
  /// primitive's duration: only that much of the motion was checked.
  Plan plan(double t, const RobotState& state);

  /// The committed primitive and the time it started, if any plan was made.
  const MotionPrimitive* committed() const { return committed_.get(); }
  double committed_since() const { return committed_t_; }
  /// The committed motion's reference state at time t; after its duration,
  /// its end pose at rest. Throws std::logic_error before the first plan,
  /// std::invalid_argument for a time that is not finite.
  RobotState reference_state(double t) const;

  /// Read access to the shared map and what the engine is made of.
  const OccupancyGrid& map() const { return *map_; }
  const ExplorerConfig& config() const { return config_; }
  const Objective& objective() const { return *objective_; }
  const Planner& planner() const { return planner_; }
  /// The human views' ROI frusta, in the order they were added.
  const std::vector<RoiFrustum>& roi_views() const { return roi_views_; }
  /// True when `p` lies in the union of the views' frusta.
  bool roi_contains(const Eigen::Vector3d& p) const;
  /// The time of the newest input, or nullopt before any.
  std::optional<double> last_time() const;

  /// map_stats_json of the map plus the engine's frame totals.
  nlohmann::json stats() const;
  /// Writes dir/map.bt, cells.ply and stats.json (stats()) together, as
  /// `coexplore map` does; `extra` keys are merged into stats.json.
  void save(const std::filesystem::path& dir, const nlohmann::json& extra = nlohmann::json::object()) const;

  /// Forgets every input: an empty map, no ROI, no committed motion. A
  /// reference from map() is invalid afterwards; a failed reset changes nothing.
  void reset();

 private:
  struct SensorTotals {
    int64_t frames = 0, points = 0, rays = 0, hits = 0, no_return = 0;
  };
  enum Stream { kHuman, kRobot, kPlan };
  void check_time(double t, Stream stream, const char* call) const;
  void check_camera(const DepthCamera& camera, const SensorConfig& sensor, const char* call) const;
  void check_pose(const Eigen::Isometry3d& world_from_camera, const char* call) const;
  // Checks every point is finite; world-frame points pass through, camera-frame
  // ones are transformed into world_.
  std::span<const Eigen::Vector3f> to_world(const Eigen::Isometry3d& world_from_camera,
                                            std::span<const Eigen::Vector3f> points, PointFrame frame,
                                            const char* call);
  FrameReport fuse(const Eigen::Isometry3d& world_from_camera, std::span<const Eigen::Vector3f> world,
                   const ScanOptions& options, SensorTotals& totals);
  FrameReport human_view(double t, const Eigen::Isometry3d& world_from_camera, const DepthCamera& camera,
                         std::span<const Eigen::Vector3f> world_points);

  ExplorerConfig config_;
  GridGeometry geometry_;
  std::unique_ptr<OccupancyGrid> map_;
  ScanIntegrator integrator_;
  std::unique_ptr<Objective> objective_;
  Planner planner_;
  ScanOptions human_scan_, robot_scan_;
  std::vector<RoiFrustum> roi_views_;
  std::unique_ptr<MotionPrimitive> committed_;
  double committed_t_ = 0.0;
  std::optional<double> last_t_[3];  // per Stream
  SensorTotals human_totals_, robot_totals_;
  std::vector<Eigen::Vector3f> world_;  // a frame's world-frame points (camera-frame input transformed)
  int64_t plans_ = 0;
};

}  // namespace coexplore
