#pragma once
// The cells the rays of a sensor traverse, with each cell's distance from the
// sensor: the objectives' beams (METHOD.md §4.1) are cast with these.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "coexplore/map/grid_geometry.h"
#include "coexplore/map/voxel_traversal.h"
#include "coexplore/map/voxel_walk.h"

namespace coexplore {

/// One traversed cell of a ray: linear index and distance mu from the sensor
/// (metres, at the midpoint of the ray's entry and exit of the cell).
struct RayCell {
  int64_t index;
  double mu;
};

/// The cells a viewpoint's rays traverse, for many rays from one origin: the
/// origin's cell is located once, and each ray is a bounded voxel walk in
/// metres (voxel_walk.h) that ends at max range or at the grid boundary,
/// leaving out the origin's cell (the sensor sits in it). Writes the cells (the
/// order and mu of a clipped traverse_segment with mu at each cell's entry-exit
/// midpoint, up to rounding; a cell the ray only touches at max range is left
/// out) to `out`, which must hold max_ray_cells(geometry, max_range) entries,
/// and returns their number.
class RayCaster {
 public:
  /// Throws std::invalid_argument unless `origin` lies inside the grid.
  RayCaster(const GridGeometry& g, const Eigen::Vector3d& origin);

  /// Upper bound on the cells one ray of `max_range` yields.
  static size_t max_ray_cells(const GridGeometry& g, double max_range) {
    return max_ray_cells(g.resolution(), max_range);
  }
  /// The same bound for cells of side `resolution`.
  static size_t max_ray_cells(double resolution, double max_range) {
    return static_cast<size_t>(3.0 * (max_range / resolution + 2.0)) + 4;
  }

  /// Writes the cells of the ray along unit `dir` out to `max_range` to `out`
  /// (max_ray_cells entries) and returns their number.
  size_t cast(const Eigen::Vector3d& dir, double max_range, RayCell* out) const;

  /// Casts four rays at once, bit for bit as four cast() calls, into
  /// lane-interleaved arrays: cell i of ray k is index[4 i + k], mu[4 i + k],
  /// and ray k has count[k] cells. index and mu must hold 4 * max_ray_cells
  /// entries. On a CPU with AVX2 one instruction steps all four rays (base/simd.h),
  /// so their dependency chains overlap; elsewhere two pairs of lanes do.
  void cast4(const Eigen::Vector3d (&dirs)[4], double max_range, int64_t* index, double* mu,
             size_t (&count)[4]) const;

  /// Casts two rays at once, bit for bit as two cast() calls: one SSE2
  /// instruction steps both, so the two dependency chains of the walk
  /// overlap. Writes n0 and n1 cells to out0 and out1.
  void cast2(const Eigen::Vector3d& dir0, const Eigen::Vector3d& dir1, double max_range, RayCell* out0,
             RayCell* out1, size_t& n0, size_t& n1) const;

 private:
  // The bounded walk of the ray along dir from the origin, t in metres.
  VoxelWalk start(const Eigen::Vector3d& dir) const {
    return begin_voxel_walk(grid_, cell_, origin_, dir, nullptr, CellIndex::Zero());
  }

  GridGeometry grid_;
  Eigen::Vector3d origin_;
  CellIndex cell_;
};

}  // namespace coexplore
