#include "coexplore/experiments/trial_metrics.h"

#include <fmt/format.h>

#include <stdexcept>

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

double time_to_reduction_fraction(const std::vector<double>& t, const std::vector<double>& bits,
                                  double fraction) {
  if (t.size() != bits.size())
    throw std::invalid_argument(fmt::format("time_to_reduction_fraction: {} times for {} values", t.size(), bits.size()));
  if (!(fraction > 0.0 && fraction <= 1.0))
    throw std::invalid_argument(fmt::format("time_to_reduction_fraction: fraction must be in (0, 1], got {}", fraction));
  if (bits.empty() || !(bits.front() - bits.back() > 0.0)) return -1.0;
  const double target = fraction * (bits.front() - bits.back());
  for (size_t i = 0; i < bits.size(); ++i) {
    if (bits.front() - bits[i] >= target) return t[i];
  }
  return t.back();
}

}  // namespace coexplore
