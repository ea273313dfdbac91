#pragma once
// Exact voxel traversal of a segment through a GridGeometry (Amanatides & Woo,
// "A Fast Voxel Traversal Algorithm for Ray Tracing", 1987).

#include <algorithm>
#include <cmath>
#include <limits>

#include "coexplore/map/grid_geometry.h"

namespace coexplore {

/// Visits, in order along the segment start -> end, every cell of the grid the
/// segment passes through (clipped to the grid box), and stops after the cell
/// holding `end` (floor convention), which is always the last cell visited when
/// `end` is inside the grid. The visitor is called as
///   bool visit(const CellIndex& cell, int64_t linear_index, double t_enter, double t_exit)
/// with t in [0, 1] the fraction of the segment; returning false stops the walk.
/// At exact corner crossings (measure zero) a cell touched at a single point may
/// be visited too: the walk steps one axis at a time.
template <class Visit>
inline void traverse_segment(const GridGeometry& g, const Eigen::Vector3d& start,
                             const Eigen::Vector3d& end, Visit&& visit) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d d = end - start;
  const Eigen::Vector3d lo = g.min();
  const Eigen::Vector3d hi = g.max();
  const double res = g.resolution();
  // Clip the segment's parameter range [0, 1] to the box (slab method).
  double t0 = 0.0, t1 = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (start[a] < lo[a] || start[a] >= hi[a]) return;
    } else {
      double ta = (lo[a] - start[a]) / d[a];
      double tb = (hi[a] - start[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
  }
  if (!(t0 <= t1)) return;
  const CellIndex& dims = g.dims();
  CellIndex c = g.cell_of(start + t0 * d);
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(c[a], 0, dims[a] - 1);
  // When the end is inside, the walk is steered to floor(end) per axis: an axis
  // stops stepping once it reaches the end cell's index. This makes the last
  // cell floor(end) even when the end sits exactly on a face, edge or corner
  // (where a tie at t = 1 would otherwise step out of it).
  const bool end_inside = g.contains(end);
  const CellIndex last = end_inside ? g.cell_of(end) : c;
  if (end_inside) {
    for (int a = 0; a < 3; ++a) {
      // Rounding of the clipped entry point put it past the end: it is the end.
      if ((last[a] - c[a]) * (d[a] > 0.0 ? 1 : d[a] < 0.0 ? -1 : 0) < 0) c[a] = last[a];
    }
  }

  int step[3];
  double t_max[3], t_delta[3];
  const auto strides = g.strides();
  int64_t idx_step[3];
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0) {
      step[a] = 1;
      t_max[a] = (lo[a] + (c[a] + 1) * res - start[a]) / d[a];
      t_delta[a] = res / d[a];
    } else if (d[a] < 0.0) {
      step[a] = -1;
      t_max[a] = (lo[a] + c[a] * res - start[a]) / d[a];
      t_delta[a] = -res / d[a];
    } else {
      step[a] = 0;
      t_max[a] = kInf;
      t_delta[a] = kInf;
    }
    if (end_inside && c[a] == last[a]) t_max[a] = kInf;  // nothing left along this axis
    idx_step[a] = step[a] * strides[a];
  }
  int64_t idx = g.linear(c);
  double t_enter = t0;
  for (;;) {
    const int axis = (t_max[0] < t_max[1]) ? (t_max[0] < t_max[2] ? 0 : 2)
                                           : (t_max[1] < t_max[2] ? 1 : 2);
    const double t_next = t_max[axis];
    // t is reported on the clipped segment and never decreases.
    const double t_exit = std::clamp(t_next, t_enter, t1);
    if (!visit(static_cast<const CellIndex&>(c), idx, t_enter, t_exit)) return;
    if (t_next == kInf) return;                // every axis reached the end cell
    if (!end_inside && t_next > t1) return;    // the clipped segment ends in this cell
    c[axis] += step[axis];
    if (c[axis] < 0 || c[axis] >= dims[axis]) return;
    idx += idx_step[axis];
    t_enter = t_exit;
    t_max[axis] = (end_inside && c[axis] == last[axis]) ? kInf : t_max[axis] + t_delta[axis];
  }
}

}  // namespace coexplore
