#pragma once
// The scan integrator's voxel walks: segments whose two ends lie inside the
// grid, steered to the end cell (voxel_walk.h), so that the last cell is
// floor(end) and every cell lies between the two end cells: no clipping and no
// bounds checks. The cells are collected into arrays and applied afterwards,
// which lets four walks run at once.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "coexplore/map/grid_geometry.h"
#include "coexplore/map/voxel_walk.h"

namespace coexplore {

/// The state of one walk before its first step (make_grid_walk).
using GridWalk = VoxelWalk;

/// Prepares the walk from start to end (both inside g), steered to the cell of
/// end; offsets are taken from `ref`.
GridWalk make_grid_walk(const GridGeometry& g, const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                        const CellIndex& ref);

/// Most cells one walk in g can yield: each axis steps at most dims - 1 times.
inline size_t max_grid_walk_cells(const GridGeometry& g) { return size_t(g.dims().sum()) + 1; }

/// Runs one walk: cell i goes to idx[i * stride] (linear index), t[i * stride]
/// (fraction of the segment at which the walk enters it, 0 for the start cell)
/// and, unless d2 is null, d2[i * stride] (squared integer offset from the
/// reference cell, for eq. 1's distance, METHOD.md §3). Returns the number of cells.
size_t run_grid_walk(const GridWalk& w, int64_t* idx, double* t, double* d2, size_t stride);

/// Runs four walks at once, bit for bit as run_grid_walk(*w[k], idx + k,
/// t + k, d2 + k, 4) for k = 0..3 (d2 may be null): one AVX2 instruction steps
/// all four where the CPU has it (base/simd.h), so their dependency chains
/// overlap. count[k] is walk k's number of cells.
void run_grid_walks4(const GridWalk* const (&w)[4], int64_t* idx, double* t, double* d2, size_t (&count)[4]);

}  // namespace coexplore
