#pragma once
// The shared map of the paper (section III-A): per cell, occupancy log-odds,
// the ROI flag and the distance to the nearest observed obstacle.

#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "coexplore/map/entropy.h"
#include "coexplore/map/grid_geometry.h"
#include "coexplore/map/occupancy_model.h"

namespace coexplore {

enum class CellState : uint8_t { kUnknown, kFree, kOccupied };

/// Cell counts by state; `roi` counts ROI cells whatever their state.
struct MapCounts {
  int64_t unknown = 0;
  int64_t free = 0;
  int64_t occupied = 0;
  int64_t roi = 0;
};

/// Dense occupancy grid (METHOD.md §1). A cell is unknown until its first
/// update; an observed cell is occupied when its log-odds is >= 0 (OctoMap's
/// threshold 0.5), else free. The grid owns its occupancy model: the clamping
/// bounds every update respects, and so which cells are certain. Map and ROI
/// entropy are kept as running sums so that reading them is O(1).
class OccupancyGrid {
 public:
  /// Log-odds at or above which an observed cell is occupied (p = 0.5).
  static constexpr float kOccupiedLogOdds = 0.0f;

  /// Throws std::invalid_argument for an invalid model.
  explicit OccupancyGrid(const GridGeometry& geometry, const OccupancyModel& model = {});

  const GridGeometry& geometry() const { return geom_; }
  /// The model whose clamping bounds this map's cells respect.
  const OccupancyModel& model() const { return model_; }
  int64_t num_cells() const { return static_cast<int64_t>(log_odds_.size()); }

  float log_odds(int64_t i) const { return log_odds_[i]; }
  double probability(int64_t i) const { return probability_from_log_odds(log_odds_[i]); }
  bool observed(int64_t i) const { return flags_[i] & kObserved; }
  bool roi(int64_t i) const { return flags_[i] & kRoi; }
  /// Distance (m) from the cell centre to the nearest hit cell centre seen along a ray (eq. 1).
  float distance(int64_t i) const { return distance_[i]; }
  CellState state(int64_t i) const {
    if (!(flags_[i] & kObserved)) return CellState::kUnknown;
    return log_odds_[i] >= kOccupiedLogOdds ? CellState::kOccupied : CellState::kFree;
  }
  /// Observed and at the lower / upper clamp of the model (within
  /// kClampLogOddsTolerance): no further update can make it more certain.
  bool at_free_clamp(int64_t i) const { return observed(i) && log_odds_[i] <= certain_free_; }
  bool at_occupied_clamp(int64_t i) const { return observed(i) && log_odds_[i] >= certain_occupied_; }

  /// l += delta, clamped to the model's [l_min, l_max]; marks the cell observed.
  void add_log_odds(int64_t i, float delta) {
    set_log_odds(i, std::min(std::max(log_odds_[i] + delta, l_min_), l_max_));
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

  // Raw arrays, indexed by GridGeometry::linear, for hot loops and bindings.
  // Decode the flags with observed() / roi(), never by their bits.
  const float* log_odds_data() const { return log_odds_.data(); }
  const uint8_t* flags_data() const { return flags_.data(); }
  const float* distance_data() const { return distance_.data(); }
  /// Writable distances for the integrator's hot loop (only ever lowered; not part of the entropy).
  float* distance_data_mut() { return distance_.data(); }

 private:
  static constexpr uint8_t kObserved = 1;
  static constexpr uint8_t kRoi = 2;

  // binary_entropy_log_odds(l), remembered for the last log-odds values seen
  // (direct-mapped by the float's bits): the same function of the same value,
  // so the running sums keep their bits, without two exp and two log1p per
  // update. The values a scan writes are few (the clamps and the sums of a
  // few hits and misses).
  double entropy(float l) {
    uint32_t bits;
    std::memcpy(&bits, &l, sizeof bits);
    Entropy& e = entropy_cache_[(bits * 2654435761u) >> (32 - kEntropyCacheBits)];
    if (e.bits != bits) e = {bits, binary_entropy_log_odds(l)};
    return e.h;
  }
  struct Entropy {
    uint32_t bits = 0xFFFFFFFFu;  // a NaN's: no log-odds has it
    double h = 0.0;
  };
  static constexpr int kEntropyCacheBits = 10;

  GridGeometry geom_;
  OccupancyModel model_;
  float l_min_, l_max_;
  double certain_free_, certain_occupied_;  // model_.certain_*_log_odds()
  std::vector<float> log_odds_;
  std::vector<uint8_t> flags_;
  std::vector<float> distance_;
  double map_entropy_ = 0.0;
  double roi_entropy_ = 0.0;
  int64_t roi_cells_ = 0;
  Eigen::Matrix<int64_t, 3, 1> roi_index_sum_ = Eigen::Matrix<int64_t, 3, 1>::Zero();
  std::array<Entropy, size_t{1} << kEntropyCacheBits> entropy_cache_{};
};

}  // namespace coexplore
