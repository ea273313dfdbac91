#include "coexplore/map/ray_caster.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "coexplore/base/simd.h"

namespace coexplore {
namespace {

// Casts kWidth<F> rays from their walks w: steps out of the origin's cell
// (not a ray cell, see cast_ray), then calls emit(n, index, mu) for cell n of
// every lane, mu the midpoint of the ray's entry into and exit from the cell,
// the exit capped at max range (METHOD.md §4.1). Returns each ray's number of cells.
template <class F, class Emit>
[[gnu::always_inline]] inline walk::Mask<F> cast_lanes(const VoxelWalk* const* w, double max_range, Emit&& emit) {
  constexpr bool kSteer = false, kOffsets = false;  // bounded by the grid; mu needs no offsets
  walk::Lanes<F> lanes = walk::load_lanes<F>(w);
  const F range = walk::splat<F>(max_range);
  const walk::Mask<F> inside = ~walk::step<kSteer, kOffsets>(lanes, walk::next_crossing(lanes), range);
  return walk::run<kSteer, kOffsets>(lanes, inside, range, [&](size_t n, const walk::Lanes<F>& l, F t_exit) {
    emit(n, l.idx, 0.5 * (l.t_enter + walk::min_lanes(t_exit, range)));
  });
}

// Lane k's cells go to out[k] (one or two rays).
template <class F>
[[gnu::always_inline]] inline walk::Mask<F> cast_to_cells(const VoxelWalk* const* w, double max_range,
                                                          RayCell* const* out) {
  return cast_lanes<F>(w, max_range, [&](size_t n, walk::Mask<F> idx, F mu) {
    for (int k = 0; k < walk::kWidth<F>; ++k) out[k][n] = {walk::get_lane(idx, k), walk::get_lane(mu, k)};
  });
}

// The lanes' cells go to the lane-interleaved arrays of cast4 (cell n of lane
// k at [4 n + k] from index and mu).
template <class F>
[[gnu::always_inline]] inline walk::Mask<F> cast_interleaved(const VoxelWalk* const* w, double max_range,
                                                             int64_t* index, double* mu) {
  return cast_lanes<F>(w, max_range, [&](size_t n, walk::Mask<F> idx, F m) {
    simd::store_lanes(index + 4 * n, idx);
    simd::store_lanes(mu + 4 * n, m);
  });
}

COEXPLORE_TARGET_AVX2 void cast4_avx2(const VoxelWalk* const (&w)[4], double max_range, int64_t* index, double* mu,
                                      size_t (&count)[4]) {
  const simd::i64x4 n = cast_interleaved<simd::f64x4>(w, max_range, index, mu);
  for (int k = 0; k < 4; ++k) count[k] = static_cast<size_t>(n[k]);
}

}  // namespace

RayCaster::RayCaster(const GridGeometry& g, const Eigen::Vector3d& origin) : grid_(g), origin_(origin) {
  if (!origin.allFinite() || !g.contains(origin)) {
    throw std::invalid_argument(
        fmt::format("ray origin ({}, {}, {}) is outside the map", origin.x(), origin.y(), origin.z()));
  }
  cell_ = g.cell_of(origin);
  for (int a = 0; a < 3; ++a) cell_[a] = std::clamp(cell_[a], 0, g.dims()[a] - 1);
}

size_t RayCaster::cast(const Eigen::Vector3d& dir, double max_range, RayCell* out) const {
  const VoxelWalk w = start(dir);
  const VoxelWalk* const one[1] = {&w};
  RayCell* const cells[1] = {out};
  return static_cast<size_t>(cast_to_cells<double>(one, max_range, cells));
}

void RayCaster::cast2(const Eigen::Vector3d& dir0, const Eigen::Vector3d& dir1, double max_range, RayCell* out0,
                      RayCell* out1, size_t& n0, size_t& n1) const {
  const VoxelWalk w0 = start(dir0), w1 = start(dir1);
  const VoxelWalk* const two[2] = {&w0, &w1};
  RayCell* const cells[2] = {out0, out1};
  const simd::i64x2 n = cast_to_cells<simd::f64x2>(two, max_range, cells);
  n0 = static_cast<size_t>(n[0]);
  n1 = static_cast<size_t>(n[1]);
}

void RayCaster::cast4(const Eigen::Vector3d (&dirs)[4], double max_range, int64_t* index, double* mu,
                      size_t (&count)[4]) const {
  // The four rays of a pattern row are neighbours of nearly the same length:
  // lanes that end first step on until all have, which beats finishing alone.
  VoxelWalk w[4];
  for (int k = 0; k < 4; ++k) w[k] = start(dirs[k]);
  const VoxelWalk* const p[4] = {&w[0], &w[1], &w[2], &w[3]};
  if (simd::use_avx2()) {
    cast4_avx2(p, max_range, index, mu, count);
    return;
  }
  // Two pairs of lanes, each writing its two lanes of the interleaved arrays.
  for (int k = 0; k < 4; k += 2) {
    const simd::i64x2 n = cast_interleaved<simd::f64x2>(p + k, max_range, index + k, mu + k);
    count[k] = static_cast<size_t>(n[0]);
    count[k + 1] = static_cast<size_t>(n[1]);
  }
}

}  // namespace coexplore
