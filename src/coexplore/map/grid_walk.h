#pragma once
// The exact voxel walk of a segment whose two ends lie inside the grid, as
// the scan integrator runs it: traverse_segment's arithmetic and tie-breaking
// (so the same cells in the same order) without clipping or bounds checks,
// since every cell lies between the two end cells. The cells are collected
// into arrays and applied afterwards, which lets four walks run at once.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "coexplore/map/grid_geometry.h"

namespace coexplore {

/// The state of one walk before its first step (make_grid_walk).
struct GridWalk {
  double t[3];         ///< fraction of the segment at the next crossing per axis (inf: none left)
  double dt[3];        ///< fraction between two crossings per axis
  int64_t idx;         ///< linear index of the start cell
  int64_t idx_step[3]; ///< linear-index step per axis
  int off[3];          ///< start cell minus the reference cell
  int step[3];         ///< -1, 0 or +1 per axis
  int left[3];         ///< crossings left per axis: |end cell - start cell|
  int remaining;       ///< sum of left
};

/// Prepares the walk from start to end (both inside g); offsets are taken from `ref`.
GridWalk make_grid_walk(const GridGeometry& g, const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                        const CellIndex& ref);

/// Most cells one walk in g can yield: each axis steps at most dims - 1 times.
inline size_t max_grid_walk_cells(const GridGeometry& g) { return size_t(g.dims().sum()) + 1; }

/// Runs one walk: cell i goes to idx[i * stride] (linear index), t[i * stride]
/// (fraction of the segment at which the walk enters it, 0 for the start cell)
/// and, unless d2 is null, d2[i * stride] (squared integer offset from the
/// reference cell). Returns the number of cells.
size_t run_grid_walk(const GridWalk& w, int64_t* idx, double* t, double* d2, size_t stride);

/// Runs four walks at once, bit for bit as run_grid_walk(*w[k], idx + k,
/// t + k, d2 + k, 4) for k = 0..3 (d2 may be null): one AVX2 instruction steps
/// all four where the CPU has it (util/simd.h), so their dependency chains
/// overlap. count[k] is walk k's number of cells.
void run_grid_walks4(const GridWalk* const (&w)[4], int64_t* idx, double* t, double* d2, size_t (&count)[4]);

}  // namespace coexplore
