#include "coexplore/sim/human_path.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/sensor/frames.h"
#include "coexplore/sim/ray_scene.h"

namespace coexplore {

void HumanWalk::validate() const {
  if (!(speed > 0.0 && std::isfinite(speed))) {
    throw std::invalid_argument(fmt::format("walking speed must be positive, got {}", speed));
  }
  for (size_t i = 0; i < waypoints.size(); ++i) {
    if (!waypoints[i].allFinite()) throw std::invalid_argument(fmt::format("waypoint {} is not finite", i));
  }
}

HumanPath::HumanPath(const HumanWalk& walk, const Eigen::Isometry3d& start)
    : start_(start), start_heading_(camera_yaw(start)), speed_(walk.speed), yaw_(walk.yaw) {
  walk.validate();
  const Eigen::Vector3d p0 = start.translation();
  points_.push_back(p0);
  cumulative_.push_back(0.0);
  const Eigen::Vector2d forward(std::cos(start_heading_), std::sin(start_heading_));
  const Eigen::Vector2d left(-forward.y(), forward.x());
  for (size_t i = 0; i < walk.waypoints.size(); ++i) {
    const Eigen::Vector2d& w = walk.waypoints[i];
    const Eigen::Vector2d xy = walk.relative ? Eigen::Vector2d(p0.head<2>() + w.x() * forward + w.y() * left) : w;
    const Eigen::Vector3d p(xy.x(), xy.y(), p0.z());
    const double step = (p - points_.back()).norm();
    if (!(step > 1e-9)) {
      throw std::invalid_argument(fmt::format("waypoint {} ({}, {}) repeats the point before it", i, xy.x(), xy.y()));
    }
    points_.push_back(p);
    cumulative_.push_back(cumulative_.back() + step);
  }
}

Eigen::Isometry3d HumanPath::pose_at(double t) const {
  if (!(t >= 0.0 && std::isfinite(t))) throw std::invalid_argument(fmt::format("walk time must be >= 0, got {}", t));
  if (t == 0.0) return start_;
  return pose_at_arc(std::min(t * speed_, length()));
}

Eigen::Isometry3d HumanPath::pose_at_arc(double s) const {
  if (points_.size() == 1) return start_;
  // The segment [k, k + 1] holding arc length s.
  size_t k = static_cast<size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin());
  k = std::min(k, points_.size() - 1) - 1;
  const Eigen::Vector3d a = points_[k], b = points_[k + 1];
  const double f = (s - cumulative_[k]) / (cumulative_[k + 1] - cumulative_[k]);
  Eigen::Isometry3d pose = start_;
  pose.translation() = a + f * (b - a);
  if (yaw_ == HeadYaw::kFollow) {
    // Turn the start orientation about world z (keeping its pitch and roll).
    const double heading = std::atan2(b.y() - a.y(), b.x() - a.x());
    pose.linear() = Eigen::AngleAxisd(heading - start_heading_, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                    start_.linear();
  }
  return pose;
}

void HumanPath::check_inside(const Eigen::AlignedBox3d& box) const {
  for (size_t i = 1; i < points_.size(); ++i) {
    if (!box.contains(points_[i])) {
      const Eigen::Vector3d& p = points_[i];
      throw std::invalid_argument(fmt::format(
          "waypoint {} ({:.6g}, {:.6g}) at head height {:.6g} lies outside the world's box [{:.6g}, {:.6g}] x "
          "[{:.6g}, {:.6g}] x [{:.6g}, {:.6g}]",
          i - 1,
          p.x(), p.y(), p.z(), box.min().x(), box.max().x(), box.min().y(), box.max().y(), box.min().z(),
          box.max().z()));
    }
  }
}

void HumanPath::check_clear(const RayScene& scene, double radius) const {
  constexpr double kStep = 0.05;
  // One sample per 5 cm: a walk of 10^15 m would take decades (check_inside bounds it).
  constexpr double kMaxLength = 1e6;
  if (!(length() <= kMaxLength)) {
    throw std::invalid_argument(fmt::format("the human's walk is {:.3g} m long, more than {:.0f} m", length(), kMaxLength));
  }
  const int64_t n = static_cast<int64_t>(std::ceil(length() / kStep));
  for (int64_t i = 0; i <= n; ++i) {
    const double s = std::min(length(), static_cast<double>(i) * kStep);
    const Eigen::Vector3d p = pose_at_arc(s).translation();
    if (scene.sphere_contact(p, radius)) {
      throw std::invalid_argument(fmt::format(
          "the human's walk passes within {} m of the world's geometry at ({:.2f}, {:.2f}, {:.2f}), {:.2f} m along it",
          radius, p.x(), p.y(), p.z(), s));
    }
  }
}

}  // namespace coexplore
