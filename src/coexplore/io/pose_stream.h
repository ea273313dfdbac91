#pragma once
// A stream of timestamped camera poses (a TUM groundtruth.txt) and the pose
// at any time between its samples: linear in position, slerp in orientation.

#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace coexplore {

/// One pose sample: world-from-camera at time t (camera optical frame: z
/// forward, x right, y down), the orientation a unit quaternion.
struct StampedPose {
  double t = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  /// The sample as an isometry (rotation from the quaternion, then translation).
  Eigen::Isometry3d isometry() const;
};

/// A sample from raw values as a reader gets them: the quaternion (x, y, z, w
/// order, as TUM writes it) normalised. Throws std::invalid_argument for a
/// non-finite value or a quaternion whose norm is not within 1% of 1 (a
/// w-first file or a corrupt line).
StampedPose make_stamped_pose(double t, const Eigen::Vector3d& position, double qx, double qy, double qz, double qw);

/// Why a time has no pose.
enum class PoseMiss {
  kNone,     ///< it has one
  kOutside,  ///< before the first or after the last sample
  kGap,      ///< farther than the allowed gap from the nearest sample
};

/// Poses sorted by strictly increasing time.
class PoseStream {
 public:
  PoseStream() = default;
  /// Throws std::invalid_argument naming the first sample whose stamp is not
  /// finite, not later than the one before or too far from it (an infinite
  /// difference).
  explicit PoseStream(std::vector<StampedPose> samples);

  const std::vector<StampedPose>& samples() const { return samples_; }
  bool empty() const { return samples_.empty(); }
  size_t size() const { return samples_.size(); }

  /// Why `t` has no pose within `max_gap` seconds of a sample (kNone when it has one).
  PoseMiss miss(double t, double max_gap) const;
  /// The pose at t, or nullopt when miss(t, max_gap) is not kNone. At a
  /// sample's own stamp it is that sample exactly; between two samples the
  /// position is interpolated linearly and the orientation by slerp (the
  /// shorter arc).
  std::optional<StampedPose> at(double t, double max_gap) const;
  /// Indices (a, b) of the samples for a finite difference at t: the last
  /// one before t and the first one after it (the sample at t itself where
  /// the stream ends). A neighbour across a gap (two samples more than
  /// 2 max_gap apart: a dropout) is not used: the difference is then taken
  /// on the other side of t's nearest sample, or a == b when neither side
  /// is covered. Requires t within the stream.
  std::pair<size_t, size_t> neighbours(double t, double max_gap) const;

 private:
  // Index of the last sample with stamp <= t (t within the stream).
  size_t floor_index(double t) const;

  std::vector<StampedPose> samples_;
};

}  // namespace coexplore
