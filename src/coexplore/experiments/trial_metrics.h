#pragma once
// The per-trial metrics that feed the study's claims (METHOD.md §9), each
// updated once per simulated second from the map and the robot's position.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "coexplore/map/occupancy_grid.h"

namespace coexplore {

/// Fraction of the seconds after the robot first entered the ROI that it spent
/// inside it. Every row from the entry on counts one second, and one inside
/// when the robot is inside then; the t = 0 row never counts.
class RoiDwell {
 public:
  /// One row: whether the robot is inside the ROI; `first` for the t = 0 row,
  /// which can start the count but never adds to it.
  void add_second(bool inside, bool first);
  /// 0 when the robot never entered (or only at t = 0 and no row followed).
  double fraction() const { return since_entry_ > 0 ? double(inside_) / since_entry_ : 0.0; }

 private:
  int64_t since_entry_ = -1, inside_ = 0;
};

/// The first second at which ROI entropy fell to half its initial value.
class RoiHalfTime {
 public:
  explicit RoiHalfTime(double initial_bits) : initial_(initial_bits) {}
  void add_second(double t, double roi_bits);
  /// -1 when it never did.
  double seconds() const { return t_; }

 private:
  double initial_, t_ = -1.0;
};

/// The first time t[i] at which the entropy bits[0] - bits[i] removed so far
/// reaches `fraction` of what is removed by the end (bits[0] - bits.back()),
/// e.g. 0.9 for "90% of the final ROI reduction"; -1 when nothing is removed by
/// the end. With clamped log-odds an entropy never reaches half its start in
/// some rooms, so a fraction of the trial's own reduction is what stays meaningful.
double time_to_reduction_fraction(const std::vector<double>& t, const std::vector<double>& bits,
                                  double fraction);

/// Which part of the hidden ROI the robot explores first: the mean distance
/// from the human of the first `count` occluded ROI cells (ROI cells still
/// unknown after the human's view) that become observed, in index order within
/// a second.
class EarlyOccludedDistance {
 public:
  /// Takes the occluded cells from the map just after the human's view.
  EarlyOccludedDistance(const OccupancyGrid& map, const Eigen::Vector3d& human, int count = 100);
  void add_second(const OccupancyGrid& map);
  /// -1 when no occluded cell was observed.
  double metres() const { return n_ > 0 ? sum_ / n_ : -1.0; }
  int64_t occluded_cells() const { return static_cast<int64_t>(cells_.size()); }

 private:
  std::vector<int64_t> cells_;
  std::vector<char> seen_;
  Eigen::Vector3d human_;
  int count_;
  double sum_ = 0.0;
  int64_t n_ = 0;
};

}  // namespace coexplore
