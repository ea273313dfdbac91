#pragma once
// Exact voxel traversal of a segment through a GridGeometry, clipped to the
// grid box: the general entry point of the voxel walk (voxel_walk.h), with a
// visitor per cell.

#include <algorithm>
#include <cmath>
#include <limits>

#include "coexplore/map/grid_geometry.h"
#include "coexplore/map/voxel_walk.h"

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

  // The shared walk (voxel_walk.h): steered to the end cell when the end is
  // inside, bounded by the grid otherwise. The cell comes from the offsets
  // from cell (0, 0, 0).
  const VoxelWalk w = begin_voxel_walk(g, c, start, d, end_inside ? &last : nullptr, CellIndex::Zero());
  const VoxelWalk* const one[1] = {&w};
  walk::Lanes<double> lanes = walk::load_lanes<double>(one);
  double t_enter = t0;
  auto emit = [&](size_t, const walk::Lanes<double>& l, double t_next) {
    // t is reported on the clipped segment and never decreases.
    const double t_exit = std::clamp(t_next, t_enter, t1);
    const CellIndex cell(static_cast<int>(l.ox), static_cast<int>(l.oy), static_cast<int>(l.oz));
    if (!visit(cell, l.idx, t_enter, t_exit)) return false;
    t_enter = t_exit;
    return true;
  };
  if (end_inside) {
    walk::run</*kSteer=*/true, /*kOffsets=*/true>(lanes, -1, kInf, emit);
  } else {
    // Past t1 the clipped segment has ended: a crossing beyond it ends the walk.
    walk::run</*kSteer=*/false, /*kOffsets=*/true>(lanes, -1, std::nextafter(t1, kInf), emit);
  }
}

}  // namespace coexplore
