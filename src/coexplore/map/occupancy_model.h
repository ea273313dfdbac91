#pragma once
// The inverse sensor model of one sensor: log-odds increments and clamping.

#include <string>

namespace coexplore {

/// Hit/miss probabilities and clamping bounds of a sensor's log-odds update.
/// Defaults are OctoMap's (p_hit 0.7, p_miss 0.4, clamp [0.1192, 0.971]).
struct OccupancyModel {
  double p_hit = 0.7;
  double p_miss = 0.4;
  double p_min = 0.1192;
  double p_max = 0.971;

  /// Throws std::invalid_argument naming the bad value unless
  /// 0 < p_min < p_miss < 0.5 < p_hit < p_max < 1 (p_min <= p_miss, p_hit <= p_max).
  void validate() const;
  float l_hit() const;
  float l_miss() const;
  float l_min() const;
  float l_max() const;
  /// Whether another model clamps to the same bounds.
  bool same_clamping(const OccupancyModel& other) const { return p_min == other.p_min && p_max == other.p_max; }
  /// logit(p_min) + kClampLogOddsTolerance: an observed cell at or below it
  /// sits at the lower clamp (METHOD.md §4.5).
  double certain_free_log_odds() const;
  /// logit(p_max) - kClampLogOddsTolerance: at or above it, at the upper clamp.
  double certain_occupied_log_odds() const;
};

/// Log-odds tolerance of the clamp comparison: far above float rounding of
/// logit(p) near +-3.5 (under 2.4e-7), far below one sensor update (|logit(0.4)| = 0.41).
inline constexpr double kClampLogOddsTolerance = 1e-4;

}  // namespace coexplore
