#include "coexplore/map/grid_geometry.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

namespace coexplore {

GridGeometry::GridGeometry(const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                           double resolution)
    : min_(min), res_(resolution) {
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    throw std::invalid_argument(fmt::format("grid resolution must be positive, got {}", resolution));
  }
  if (!min.allFinite() || !max.allFinite()) {
    throw std::invalid_argument("grid box has a non-finite corner");
  }
  for (int a = 0; a < 3; ++a) {
    if (!(min[a] < max[a])) {
      throw std::invalid_argument(fmt::format(
          "grid box min must be below max on every axis, got min {} >= max {} on axis {}", min[a],
          max[a], "xyz"[a]));
    }
    // Tolerate a box that is a whole number of cells up to rounding error.
    const double n = std::ceil((max[a] - min[a]) / resolution - 1e-9);
    if (n > std::numeric_limits<int>::max() / 4) {
      throw std::invalid_argument(fmt::format("grid has too many cells along {}", "xyz"[a]));
    }
    dims_[a] = static_cast<int>(std::max(1.0, n));
  }
  if (num_cells() > (int64_t{1} << 31)) {
    throw std::invalid_argument(fmt::format("grid has {} cells, more than 2^31", num_cells()));
  }
}

GridGeometry GridGeometry::Planar(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy,
                                  double resolution) {
  return GridGeometry({min_xy.x(), min_xy.y(), 0.0}, {max_xy.x(), max_xy.y(), resolution},
                      resolution);
}

CellIndex GridGeometry::cell(int64_t linear) const {
  const int64_t plane = int64_t(dims_.x()) * dims_.y();
  const int z = static_cast<int>(linear / plane);
  const int64_t r = linear - z * plane;
  return {static_cast<int>(r % dims_.x()), static_cast<int>(r / dims_.x()), z};
}

}  // namespace coexplore
