#pragma once
// A walking human for the simulator: the head camera moves from its start
// pose through waypoints at a constant speed, at the start height, its yaw
// following the walk or staying fixed.

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace coexplore {

class RayScene;

/// Where the head camera looks while the human walks.
enum class HeadYaw {
  kFollow,  ///< along the segment being walked (after the walk: the last one)
  kFixed,   ///< the start pose's orientation throughout
};

/// A walk: waypoints after the start position, in the world's xy or in the
/// start pose's own frame (x forward along its heading, y to its left).
struct HumanWalk {
  std::vector<Eigen::Vector2d> waypoints;
  bool relative = false;  ///< waypoints in the start pose's frame instead of the world's
  double speed = 1.0;     ///< m/s along the path
  HeadYaw yaw = HeadYaw::kFollow;

  /// No waypoints: the human stands still.
  bool empty() const { return waypoints.empty(); }
  /// Throws std::invalid_argument naming the bad value (a non-finite
  /// waypoint, a non-positive speed).
  void validate() const;
};

/// The walk laid out from a start pose.
class HumanPath {
 public:
  /// `start` is the head camera's world-from-camera pose at t = 0 (camera z
  /// forward, y down). Throws std::invalid_argument for an invalid walk or a
  /// waypoint equal to the one before it.
  HumanPath(const HumanWalk& walk, const Eigen::Isometry3d& start);

  /// The head camera at time t >= 0: the start pose at t = 0 (the paper's
  /// view), then on the path; after its end, at the last waypoint.
  Eigen::Isometry3d pose_at(double t) const;
  /// The path's corners in the world, from the start, at head height.
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  double length() const { return cumulative_.back(); }
  /// Seconds the walk takes (0 when standing still).
  double duration() const { return length() / speed_; }
  /// Throws std::invalid_argument naming the first waypoint outside `box`
  /// (the world's, which the map spans): the engine could not fuse a view there.
  void check_inside(const Eigen::AlignedBox3d& box) const;
  /// Throws std::invalid_argument naming the first point of the path (sampled
  /// every 5 cm) whose sphere of `radius` touches the world: a walk through a
  /// wall; or a path longer than 1000 km.
  void check_clear(const RayScene& scene, double radius) const;

 private:
  Eigen::Isometry3d start_;
  double start_heading_;  // heading of the start pose's optical axis about world z
  double speed_;
  HeadYaw yaw_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> cumulative_;  // path length at each point

  // The head camera after walking arc length s in [0, length()].
  Eigen::Isometry3d pose_at_arc(double s) const;
};

}  // namespace coexplore
