#pragma once
// The shared map of the paper (section III-A): per cell, occupancy log-odds,
// the ROI flag and the distance to the nearest observed obstacle.

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "coexplore/map/entropy.h"
#include "coexplore/map/grid_geometry.h"

namespace coexplore {

enum class CellState : uint8_t { kUnknown, kFree, kOccupied };

/// Cell counts by state; `roi` counts ROI cells whatever their state.
struct MapCounts {
  int64_t unknown = 0;
  int64_t free = 0;
  int64_t occupied = 0;
  int64_t roi = 0;
};

/// Dense occupancy grid. A cell is unknown until its first update; an observed
/// cell is occupied when its log-odds is >= 0 (OctoMap's threshold 0.5), else free.
/// Map and ROI entropy are kept as running sums so that reading them is O(1).
class OccupancyGrid {
 public:
  static constexpr uint8_t kObserved = 1;
  static constexpr uint8_t kRoi = 2;

  explicit OccupancyGrid(const GridGeometry& geometry);

  const GridGeometry& geometry() const { return geom_; }
  int64_t num_cells() const { return static_cast<int64_t>(log_odds_.size()); }

  float log_odds(int64_t i) const { return log_odds_[i]; }
  double probability(int64_t i) const { return probability_from_log_odds(log_odds_[i]); }
  bool observed(int64_t i) const { return flags_[i] & kObserved; }
  bool roi(int64_t i) const { return flags_[i] & kRoi; }
  /// Distance (m) from the cell centre to the nearest hit cell centre seen along a ray (eq. 1).
  float distance(int64_t i) const { return distance_[i]; }
  CellState state(int64_t i) const {
    if (!(flags_[i] & kObserved)) return CellState::kUnknown;
    return log_odds_[i] >= 0.0f ? CellState::kOccupied : CellState::kFree;
  }

  /// l += delta, clamped to [l_min, l_max]; marks the cell observed.
  void add_log_odds(int64_t i, float delta, float l_min, float l_max) {
    set_log_odds(i, std::min(std::max(log_odds_[i] + delta, l_min), l_max));
  }
  /// Sets a cell's log-odds and marks it observed (used by readers and tests).
  void set_log_odds(int64_t i, float l);
  void set_roi(int64_t i, bool in_roi);
  /// d_i = min(d_i, d).
  void lower_distance(int64_t i, float d) {
    if (d < distance_[i]) distance_[i] = d;
  }

  /// Sum of cell entropies (bits) over the grid, and over ROI cells.
  double map_entropy_bits() const { return map_entropy_; }
  double roi_entropy_bits() const { return roi_entropy_; }
  /// Recomputes both sums from scratch (the running sums must agree with it).
  std::pair<double, double> recompute_entropy_bits() const;
  MapCounts counts() const;
  /// The mean centre of the ROI cells, or nullopt when there are none. Kept
  /// as exact integer sums of cell indices, so it costs nothing to read and
  /// does not depend on the order the ROI was marked in.
  std::optional<Eigen::Vector3d> roi_centroid() const;

  // Raw arrays, indexed by GridGeometry::linear, for hot loops.
  const float* log_odds_data() const { return log_odds_.data(); }
  const uint8_t* flags_data() const { return flags_.data(); }
  const float* distance_data() const { return distance_.data(); }
  /// Writable distances for the integrator's hot loop (only ever lowered; not part of the entropy).
  float* distance_data_mut() { return distance_.data(); }

 private:
  GridGeometry geom_;
  std::vector<float> log_odds_;
  std::vector<uint8_t> flags_;
  std::vector<float> distance_;
  double map_entropy_ = 0.0;
  double roi_entropy_ = 0.0;
  int64_t roi_cells_ = 0;
  Eigen::Matrix<int64_t, 3, 1> roi_index_sum_ = Eigen::Matrix<int64_t, 3, 1>::Zero();
};

}  // namespace coexplore
