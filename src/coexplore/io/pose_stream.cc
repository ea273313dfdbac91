#include "coexplore/io/pose_stream.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace coexplore {

Eigen::Isometry3d StampedPose::isometry() const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = orientation.toRotationMatrix();
  pose.translation() = position;
  return pose;
}

StampedPose make_stamped_pose(double t, const Eigen::Vector3d& position, double qx, double qy, double qz, double qw) {
  if (!std::isfinite(t)) throw std::invalid_argument(fmt::format("time stamp is not finite ({})", t));
  if (!position.allFinite()) throw std::invalid_argument("position is not finite");
  const Eigen::Quaterniond q(qw, qx, qy, qz);
  if (!q.coeffs().allFinite()) throw std::invalid_argument("quaternion is not finite");
  const double norm = q.norm();
  // TUM files carry 4 decimals (norm off by ~1e-4); a norm far from 1 means
  // the columns are not qx qy qz qw or the line is corrupt.
  if (!(std::fabs(norm - 1.0) <= 0.01)) {
    throw std::invalid_argument(fmt::format("quaternion norm {:.6g} is not 1 (order: qx qy qz qw)", norm));
  }
  return {t, position, q.normalized()};
}

PoseStream::PoseStream(std::vector<StampedPose> samples) : samples_(std::move(samples)) {
  for (size_t i = 0; i < samples_.size(); ++i) {
    const double t = samples_[i].t;
    if (!std::isfinite(t)) throw std::invalid_argument(fmt::format("pose {}: time stamp is not finite", i));
    if (i > 0 && !(t > samples_[i - 1].t)) {
      throw std::invalid_argument(fmt::format("pose {}: time stamp {} is not later than the one before ({})",
                                              i, t, samples_[i - 1].t));
    }
    // at() divides by the difference of neighbouring stamps.
    if (i > 0 && !std::isfinite(t - samples_[i - 1].t)) {
      throw std::invalid_argument(
          fmt::format("pose {}: time stamp {} is too far from the one before ({})", i, t, samples_[i - 1].t));
    }
  }
}

size_t PoseStream::floor_index(double t) const {
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                                   [](double v, const StampedPose& s) { return v < s.t; });
  return static_cast<size_t>(it - samples_.begin()) - 1;
}

PoseMiss PoseStream::miss(double t, double max_gap) const {
  if (samples_.empty() || !(t >= samples_.front().t && t <= samples_.back().t)) return PoseMiss::kOutside;
  const size_t i = floor_index(t);
  double gap = t - samples_[i].t;
  if (i + 1 < samples_.size()) gap = std::min(gap, samples_[i + 1].t - t);
  return gap <= max_gap ? PoseMiss::kNone : PoseMiss::kGap;
}

std::optional<StampedPose> PoseStream::at(double t, double max_gap) const {
  if (miss(t, max_gap) != PoseMiss::kNone) return std::nullopt;
  const size_t i = floor_index(t);
  const StampedPose& a = samples_[i];
  // At a sample's own stamp: that sample bit for bit (a recording replays exactly).
  if (t == a.t) return a;
  const StampedPose& b = samples_[i + 1];
  const double s = (t - a.t) / (b.t - a.t);
  return StampedPose{t, a.position + s * (b.position - a.position), a.orientation.slerp(s, b.orientation)};
}

std::pair<size_t, size_t> PoseStream::neighbours(double t, double max_gap) const {
  if (samples_.empty() || !(t >= samples_.front().t && t <= samples_.back().t)) {
    throw std::invalid_argument(fmt::format("neighbours: time {} lies outside the pose stream", t));
  }
  const size_t n = samples_.size();
  // Samples i and i + 1 bracket a covered stretch: no time between them is
  // farther than max_gap from both.
  auto covered = [&](size_t i) { return i + 1 < n && samples_[i + 1].t - samples_[i].t <= 2.0 * max_gap; };
  const size_t i = floor_index(t);
  // The differences about sample k: the covered stretches on either side of it.
  auto about = [&](size_t k) -> std::pair<size_t, size_t> {
    return {k > 0 && covered(k - 1) ? k - 1 : k, covered(k) ? k + 1 : k};
  };
  if (samples_[i].t == t) return about(i);
  if (covered(i)) return {i, i + 1};
  // Across a dropout: t is within max_gap of one of the two (or has no pose).
  return t - samples_[i].t <= samples_[i + 1].t - t ? about(i) : about(i + 1);
}

}  // namespace coexplore
