#pragma once
// The rays a candidate viewpoint casts, and the cells one ray traverses.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "coexplore/map/grid_geometry.h"
#include "coexplore/map/voxel_traversal.h"

namespace coexplore {

/// Unit ray directions of a viewpoint. Camera-frame directions turn with the
/// viewpoint's orientation; world-frame ones (the planar fan) do not.
struct RayPattern {
  std::vector<Eigen::Vector3d> directions;
  bool world_frame = false;
};

/// A grid of rays filling a pinhole field of view (camera frame, z forward):
/// ceil(hfov / spacing) x ceil(vfov / spacing) rays at the centres of equal
/// angular steps, direction (tan a, tan b, 1) normalised. Throws
/// std::invalid_argument for a field of view outside (0, pi) or a non-positive spacing.
RayPattern camera_ray_pattern(double hfov, double vfov, double spacing);

/// An omnidirectional fan of `beams` rays in the world xy-plane at angles
/// 2 pi (k + 1/2) / beams (the half step keeps rays off the diagonals through
/// cell corners). Throws std::invalid_argument for beams < 1.
RayPattern planar_fan_pattern(int beams);

/// One traversed cell of a ray: linear index and distance mu from the sensor
/// (metres, at the midpoint of the ray's entry and exit of the cell).
struct RayCell {
  int64_t index;
  double mu;
};

/// Appends to `out` the cells the ray origin + t * dir (|dir| = 1, t in
/// [0, max_range]) traverses, in order, stopping at the map boundary. The cell
/// holding the origin is left out: the sensor sits in it, and counting it on
/// every ray would weigh it once per ray. `origin` must be inside the grid.
inline void cast_ray(const GridGeometry& g, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                     double max_range, std::vector<RayCell>& out) {
  bool first = true;
  traverse_segment(g, origin, origin + dir * max_range,
                   [&](const CellIndex&, int64_t idx, double t_enter, double t_exit) {
                     if (first) {
                       first = false;
                       return true;
                     }
                     out.push_back({idx, 0.5 * (t_enter + t_exit) * max_range});
                     return true;
                   });
}

/// The fast path of cast_ray for many rays from one origin: the origin's cell is
/// located once. Writes the cells (same order and mu as cast_ray, up to rounding;
/// a cell the ray only touches at max range is left out) to `out`, which must
/// hold max_ray_cells(geometry, max_range) entries, and returns their number.
class RayCaster {
 public:
  /// Throws std::invalid_argument unless `origin` lies inside the grid.
  RayCaster(const GridGeometry& g, const Eigen::Vector3d& origin);

  /// Upper bound on the cells one ray of `max_range` yields.
  static size_t max_ray_cells(const GridGeometry& g, double max_range) {
    return static_cast<size_t>(3.0 * (max_range / g.resolution() + 2.0)) + 4;
  }

  size_t cast(const Eigen::Vector3d& dir, double max_range, RayCell* out) const {
    double t_max[3], t_delta[3];
    int64_t idx_step[3];
    int c[3], step[3], bound[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = cell_[a];
      const double d = dir[a];
      if (d > 0.0) {
        step[a] = 1;
        bound[a] = dims_[a];
        t_max[a] = (lo_[a] + (c[a] + 1) * res_ - origin_[a]) / d;
        t_delta[a] = res_ / d;
      } else if (d < 0.0) {
        step[a] = -1;
        bound[a] = -1;
        t_max[a] = (lo_[a] + c[a] * res_ - origin_[a]) / d;
        t_delta[a] = -res_ / d;
      } else {
        step[a] = 0;
        bound[a] = -2;
        t_max[a] = std::numeric_limits<double>::infinity();
        t_delta[a] = 0.0;
      }
      idx_step[a] = step[a] * stride_[a];
    }
    int64_t idx = index_;
    size_t n = 0;
    double t_enter = 0.0;
    bool first = true;  // the origin's own cell is not emitted
    for (;;) {
      // Branch-free argmin: the axis sequence is data-dependent, so branches here
      // mispredict about every other cell.
      const bool x_lt_y = t_max[0] < t_max[1];
      const double t_xy = x_lt_y ? t_max[0] : t_max[1];
      const int a_xy = x_lt_y ? 0 : 1;
      const bool xy_lt_z = t_xy < t_max[2];
      const int axis = xy_lt_z ? a_xy : 2;
      const double t_next = xy_lt_z ? t_xy : t_max[2];
      if (!first) out[n++] = {idx, 0.5 * (t_enter + std::min(t_next, max_range))};
      first = false;
      if (t_next >= max_range) break;
      c[axis] += step[axis];
      if (c[axis] == bound[axis]) break;
      idx += idx_step[axis];
      t_enter = t_next;
      t_max[axis] += t_delta[axis];
    }
    return n;
  }

 private:
  Eigen::Vector3d origin_, lo_;
  double res_;
  int cell_[3], dims_[3];
  int64_t stride_[3], index_;
};

}  // namespace coexplore
