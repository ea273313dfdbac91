#include "coexplore/map/occupancy_model.h"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/map/entropy.h"

namespace coexplore {

void OccupancyModel::validate() const {
  auto in_unit = [](double p, const char* name) {
    if (!(p > 0.0 && p < 1.0)) {
      throw std::invalid_argument(fmt::format("{} must be in (0, 1), got {}", name, p));
    }
  };
  in_unit(p_hit, "p_hit");
  in_unit(p_miss, "p_miss");
  in_unit(p_min, "p_min");
  in_unit(p_max, "p_max");
  if (!(p_hit > 0.5)) throw std::invalid_argument(fmt::format("p_hit must exceed 0.5, got {}", p_hit));
  if (!(p_miss < 0.5)) throw std::invalid_argument(fmt::format("p_miss must be below 0.5, got {}", p_miss));
  if (!(p_min < 0.5 && p_max > 0.5)) {
    throw std::invalid_argument(
        fmt::format("clamping bounds must straddle 0.5, got [{}, {}]", p_min, p_max));
  }
}

float OccupancyModel::l_hit() const { return static_cast<float>(log_odds_from_probability(p_hit)); }
float OccupancyModel::l_miss() const { return static_cast<float>(log_odds_from_probability(p_miss)); }
float OccupancyModel::l_min() const { return static_cast<float>(log_odds_from_probability(p_min)); }
float OccupancyModel::l_max() const { return static_cast<float>(log_odds_from_probability(p_max)); }

double OccupancyModel::certain_free_log_odds() const {
  return std::log(p_min / (1.0 - p_min)) + kClampLogOddsTolerance;
}

double OccupancyModel::certain_occupied_log_odds() const {
  return std::log(p_max / (1.0 - p_max)) - kClampLogOddsTolerance;
}

}  // namespace coexplore
