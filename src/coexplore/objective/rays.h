#pragma once
// The rays a candidate viewpoint casts, and the cells one ray traverses.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <limits>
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
    return max_ray_cells(g.resolution(), max_range);
  }
  /// The same bound for cells of side `resolution`.
  static size_t max_ray_cells(double resolution, double max_range) {
    return static_cast<size_t>(3.0 * (max_range / resolution + 2.0)) + 4;
  }

  /// Writes the cells of the ray along unit `dir` out to `max_range` to `out`
  /// (max_ray_cells entries) and returns their number.
  size_t cast(const Eigen::Vector3d& dir, double max_range, RayCell* out) const {
    Walk w = start(dir);
    if (!leave_origin(w, max_range)) return 0;
    return walk(w, max_range, out, 0);
  }

  /// Casts four rays at once, bit for bit as four cast() calls, into
  /// lane-interleaved arrays: cell i of ray k is index[4 i + k], mu[4 i + k],
  /// and ray k has count[k] cells. index and mu must hold 4 * max_ray_cells
  /// entries. On a CPU with AVX2 one instruction steps all four rays (simd.h),
  /// so their dependency chains overlap; elsewhere it runs cast2 twice.
  void cast4(const Eigen::Vector3d (&dirs)[4], double max_range, int64_t* index, double* mu,
             size_t (&count)[4]) const;

  /// Casts two rays at once, bit for bit as two cast() calls: while both are
  /// inside, one SSE2 instruction steps both, so the two dependency chains of
  /// the walk overlap. Writes n0 and n1 cells to out0 and out1.
  void cast2(const Eigen::Vector3d& dir0, const Eigen::Vector3d& dir1, double max_range, RayCell* out0,
             RayCell* out1, size_t& n0, size_t& n1) const;

 private:
  // The state of one ray's walk: per axis the next boundary crossing t, its
  // spacing, the linear-index step and the crossings left before the ray
  // leaves the grid; the current cell and the t at which the ray entered it.
  struct Walk {
    double t[3], dt[3];
    int64_t di[3], left[3];
    int64_t idx;
    double t_enter;
  };

  Walk start(const Eigen::Vector3d& dir) const {
    Walk w;
    for (int a = 0; a < 3; ++a) {
      const double d = dir[a];
      if (d > 0.0) {
        w.t[a] = (lo_[a] + (cell_[a] + 1) * res_ - origin_[a]) / d;
        w.dt[a] = res_ / d;
        w.di[a] = stride_[a];
        w.left[a] = dims_[a] - 1 - cell_[a];
      } else if (d < 0.0) {
        w.t[a] = (lo_[a] + cell_[a] * res_ - origin_[a]) / d;
        w.dt[a] = -res_ / d;
        w.di[a] = -stride_[a];
        w.left[a] = cell_[a];
      } else {
        w.t[a] = std::numeric_limits<double>::infinity();
        w.dt[a] = 0.0;
        w.di[a] = 0;
        w.left[a] = std::numeric_limits<int64_t>::max();
      }
    }
    w.idx = index_;
    w.t_enter = 0.0;
    return w;
  }

  // Steps out of the origin's cell (which is not emitted); false when the ray
  // ends inside it (max range reached or the next cell outside the grid).
  static bool leave_origin(Walk& w, double max_range) {
    const bool x_lt_y = w.t[0] < w.t[1];
    const double t_xy = x_lt_y ? w.t[0] : w.t[1];
    const bool xy_lt_z = t_xy < w.t[2];
    const double t_next = xy_lt_z ? t_xy : w.t[2];
    if (t_next >= max_range) return false;
    const int a = xy_lt_z ? (x_lt_y ? 0 : 1) : 2;
    if (w.left[a] == 0) return false;
    --w.left[a];
    w.idx += w.di[a];
    w.t[a] += w.dt[a];
    w.t_enter = t_next;
    return true;
  }

  void cast4_avx2(Walk (&w)[4], const bool (&alive)[4], double max_range, int64_t* index, double* mu,
                  size_t (&count)[4]) const;

  // Emits cells from the current one on, starting at out[n]; returns the count.
  static size_t walk(Walk& w, double max_range, RayCell* out, size_t n) {
    // Scalars, so that the loop keeps them in registers: indexing arrays by the
    // chosen axis sent the loop-carried t through memory (store forwarding on every cell).
    double tx = w.t[0], ty = w.t[1], tz = w.t[2];
    const double dtx = w.dt[0], dty = w.dt[1], dtz = w.dt[2];
    int64_t lx = w.left[0], ly = w.left[1], lz = w.left[2];
    int64_t idx = w.idx;
    double t_enter = w.t_enter;
    for (;;) {
      // Ties go to the later axis.
      const bool x_lt_y = tx < ty;
      const double t_xy = x_lt_y ? tx : ty;
      const bool xy_lt_z = t_xy < tz;
      const double t_next = xy_lt_z ? t_xy : tz;
      out[n++] = {idx, 0.5 * (t_enter + std::min(t_next, max_range))};
      if (t_next >= max_range) break;
      const bool ax = xy_lt_z && x_lt_y, ay = xy_lt_z && !x_lt_y, az = !xy_lt_z;
      const int64_t l = ax ? lx : ay ? ly : lz;
      if (l == 0) break;  // the next cell is outside the grid
      lx -= ax;
      ly -= ay;
      lz -= az;
      idx += ax ? w.di[0] : ay ? w.di[1] : w.di[2];
      tx += ax ? dtx : 0.0;
      ty += ay ? dty : 0.0;
      tz += az ? dtz : 0.0;
      t_enter = t_next;
    }
    return n;
  }

  Eigen::Vector3d origin_, lo_;
  double res_;
  int cell_[3], dims_[3];
  int64_t stride_[3], index_;
};

}  // namespace coexplore
