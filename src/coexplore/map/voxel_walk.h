#pragma once
// The voxel walk (Amanatides & Woo, "A Fast Voxel Traversal Algorithm for Ray
// Tracing", 1987), written once for the scan integrator (grid_walk.h), the ray
// caster (ray_caster.h) and the clipped traversal (voxel_traversal.h).
//
// A walk follows the line start + t d. Per axis it keeps the t of its next
// crossing of a cell face, the t between two crossings, the linear-index step
// of a crossing and the number of crossings left. A step takes the axis whose
// crossing is nearest, ties going to the later axis, and moves into that
// neighbour. The code is a template over the lane type F: double runs one
// walk; simd::f64x2, f64x4 and f64x8 (grid_walk.cc's AVX-512 build, see
// voxel_walk_lanes.inc) run two, four or eight side by side, one vector
// instruction per operation and lane masks (all bits set where true) in place
// of branches, so that the walks' dependency chains overlap. Every lane does
// the one-walk IEEE operations in the same order, so any lane count gives the
// same bits as one walk at a time.
//
// What "crossings left" counts is the walk's mode:
//  - steered: the crossings up to a known end cell. An axis with none left
//    crosses no more (its t is inf), so the walk ends exactly in the end cell
//    whatever rounding does to t, once every t is inf.
//  - bounded: the crossings before the grid's boundary. The walk ends in the
//    cell whose nearest crossing would leave the grid.
// Either way the walk also ends in the cell whose nearest crossing is at or
// beyond `stop_at` (a ray's range; inf for a steered walk).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <type_traits>

#include "coexplore/base/simd.h"
#include "coexplore/map/grid_geometry.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace coexplore {

/// One walk before its next step (begin_voxel_walk), the unit walk::load_lanes
/// gathers into lanes; see the file comment for the modes.
struct VoxelWalk {
  double t[3];      ///< t of the next crossing per axis (inf: none)
  double dt[3];     ///< t between two crossings per axis
  int64_t di[3];    ///< linear-index step of a crossing per axis
  int64_t idx;      ///< linear index of the current cell
  int32_t left[3];  ///< crossings left per axis (the mode's count)
  int32_t off[3];   ///< current cell minus the reference cell
  int32_t step[3];  ///< -1, 0 or +1 per axis
};

/// The walk along start + t d from cell c of g (the cell of its first point,
/// which may be a clipped entry point). It is steered to
/// *end_cell when that is given (a cell in the direction d from c) and bounded
/// by the grid otherwise. Offsets are taken from `ref`.
inline VoxelWalk begin_voxel_walk(const GridGeometry& g, const CellIndex& c, const Eigen::Vector3d& start,
                                  const Eigen::Vector3d& d, const CellIndex* end_cell, const CellIndex& ref) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double res = g.resolution();
  const auto strides = g.strides();
  VoxelWalk w;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0) {
      w.t[a] = (g.min()[a] + (c[a] + 1) * res - start[a]) / d[a];
      w.dt[a] = res / d[a];
      w.step[a] = 1;
    } else if (d[a] < 0.0) {
      w.t[a] = (g.min()[a] + c[a] * res - start[a]) / d[a];
      w.dt[a] = -res / d[a];
      w.step[a] = -1;
    } else {
      w.t[a] = kInf;
      w.dt[a] = kInf;
      w.step[a] = 0;
    }
    w.di[a] = w.step[a] * strides[a];
    if (end_cell != nullptr) {
      w.left[a] = std::abs((*end_cell)[a] - c[a]);
      if (w.left[a] == 0) w.t[a] = kInf;
    } else {
      w.left[a] = d[a] > 0.0   ? g.dims()[a] - 1 - c[a]
                  : d[a] < 0.0 ? c[a]
                               : std::numeric_limits<int32_t>::max();
    }
    w.off[a] = c[a] - ref[a];
  }
  w.idx = g.linear(c);
  return w;
}

namespace walk {

template <class F>
struct LaneTraits;
template <>
struct LaneTraits<double> {
  using Mask = int64_t;
  static constexpr int kWidth = 1;
};
template <>
struct LaneTraits<simd::f64x2> {
  using Mask = simd::i64x2;
  static constexpr int kWidth = 2;
};
template <>
struct LaneTraits<simd::f64x4> {
  using Mask = simd::i64x4;
  static constexpr int kWidth = 4;
};
template <>
struct LaneTraits<simd::f64x8> {
  using Mask = simd::i64x8;
  static constexpr int kWidth = 8;
};

/// The integer lanes of F: masks, counts and linear indices.
template <class F>
using Mask = typename LaneTraits<F>::Mask;
/// The number of walks F runs.
template <class F>
inline constexpr int kWidth = LaneTraits<F>::kWidth;

#include "coexplore/map/voxel_walk_lanes.inc"

}  // namespace walk
}  // namespace coexplore
