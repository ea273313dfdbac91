#include "coexplore/experiments/trial_metrics.h"

namespace coexplore {

void RoiDwell::add_second(bool inside, bool first) {
  if (inside && since_entry_ < 0) since_entry_ = 0;
  if (since_entry_ >= 0 && !first) {
    ++since_entry_;
    inside_ += inside;
  }
}

void RoiHalfTime::add_second(double t, double roi_bits) {
  if (t_ < 0 && roi_bits <= 0.5 * initial_) t_ = t;
}

EarlyOccludedDistance::EarlyOccludedDistance(const OccupancyGrid& map, const Eigen::Vector3d& human, int count)
    : human_(human), count_(count) {
  for (int64_t i = 0; i < map.num_cells(); ++i)
    if (map.roi(i) && !map.observed(i)) cells_.push_back(i);
  seen_.assign(cells_.size(), 0);
}

void EarlyOccludedDistance::add_second(const OccupancyGrid& map) {
  for (size_t j = 0; j < cells_.size() && n_ < count_; ++j) {
    if (!seen_[j] && map.observed(cells_[j])) {
      seen_[j] = 1;
      sum_ += (map.geometry().center(cells_[j]) - human_).norm();
      ++n_;
    }
  }
}

}  // namespace coexplore
