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
    // Per axis: next boundary crossing t, its spacing, the linear-index step and
    // the crossings left before the ray leaves the grid. Scalars, so that the
    // loop keeps them in registers: indexing arrays by the chosen axis sent the
    // loop-carried t through memory (store forwarding on every cell).
    double t[3], dt[3];
    int64_t di[3];
    int left[3];
    for (int a = 0; a < 3; ++a) {
      const double d = dir[a];
      if (d > 0.0) {
        t[a] = (lo_[a] + (cell_[a] + 1) * res_ - origin_[a]) / d;
        dt[a] = res_ / d;
        di[a] = stride_[a];
        left[a] = dims_[a] - 1 - cell_[a];
      } else if (d < 0.0) {
        t[a] = (lo_[a] + cell_[a] * res_ - origin_[a]) / d;
        dt[a] = -res_ / d;
        di[a] = -stride_[a];
        left[a] = cell_[a];
      } else {
        t[a] = std::numeric_limits<double>::infinity();
        dt[a] = 0.0;
        di[a] = 0;
        left[a] = std::numeric_limits<int>::max();
      }
    }
    double tx = t[0], ty = t[1], tz = t[2];
    const double dtx = dt[0], dty = dt[1], dtz = dt[2];
    int lx = left[0], ly = left[1], lz = left[2];
    int64_t idx = index_;
    size_t n = 0;
    double t_enter = 0.0;
    bool emit = false;  // the origin's own cell is not emitted
    for (;;) {
      // Branch-free argmin (ties go to the later axis, as before): the axis
      // sequence is data-dependent, so branches here mispredict about every other cell.
      const bool x_lt_y = tx < ty;
      const double t_xy = x_lt_y ? tx : ty;
      const bool xy_lt_z = t_xy < tz;
      const double t_next = xy_lt_z ? t_xy : tz;
      if (emit) out[n++] = {idx, 0.5 * (t_enter + std::min(t_next, max_range))};
      emit = true;
      if (t_next >= max_range) break;
      const bool ax = xy_lt_z && x_lt_y, ay = xy_lt_z && !x_lt_y, az = !xy_lt_z;
      const int l = ax ? lx : ay ? ly : lz;
      if (l == 0) break;  // the next cell is outside the grid
      lx -= ax;
      ly -= ay;
      lz -= az;
      idx += ax ? di[0] : ay ? di[1] : di[2];
      tx += ax ? dtx : 0.0;
      ty += ay ? dty : 0.0;
      tz += az ? dtz : 0.0;
      t_enter = t_next;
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
