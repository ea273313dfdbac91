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
  double cells[3];
  for (int a = 0; a < 3; ++a) {
    if (!(min[a] < max[a])) {
      throw std::invalid_argument(fmt::format(
          "grid box min must be below max on every axis, got min {} >= max {} on axis {}", min[a],
          max[a], "xyz"[a]));
    }
    // Tolerate a box that is a whole number of cells up to rounding error.
    cells[a] = std::max(1.0, std::ceil((max[a] - min[a]) / resolution - 1e-9));
  }
  // Counted in floating point, where nothing wraps: the per-axis counts may not
  // even fit an int, and below the limit the product is exact.
  const double total = cells[0] * cells[1] * cells[2];
  if (!(total <= double(kMaxGridCells))) {
    throw std::invalid_argument(fmt::format(
        "grid of {:.0f} x {:.0f} x {:.0f} cells of {} m has {:.4g} cells ({:.4g} GB), more than the limit of 2^31",
        cells[0], cells[1], cells[2], resolution, total, total * kMapBytesPerCell / 1e9));
  }
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>(cells[a]);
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
