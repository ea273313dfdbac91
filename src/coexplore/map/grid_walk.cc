#include "coexplore/map/grid_walk.h"

#include <limits>

#include "coexplore/base/simd.h"

namespace coexplore {
namespace {

// Runs kWidth<F> steered walks; cell i of walk k goes to [i * stride + k] of
// each array (stride = kWidth<F> for lanes).
template <class F, bool kOffsets>
[[gnu::always_inline]] inline walk::Mask<F> run_walks(const GridWalk* const* w, int64_t* idx, double* t,
                                                      double* d2, size_t stride) {
  walk::Lanes<F> lanes = walk::load_lanes<F>(w);
  const walk::Mask<F> all = ~walk::Mask<F>{};
  const F inf = walk::splat<F>(std::numeric_limits<double>::infinity());
  return walk::run</*kSteer=*/true, kOffsets>(lanes, all, inf, [&](size_t n, const walk::Lanes<F>& l, F) {
    simd::store_lanes(idx + n * stride, l.idx);
    simd::store_lanes(t + n * stride, l.t_enter);
    // Offsets are exact small integers held in doubles: d2 is exact too.
    if constexpr (kOffsets) simd::store_lanes(d2 + n * stride, l.ox * l.ox + l.oy * l.oy + l.oz * l.oz);
  });
}

// One build per offsets setting: the loop without offsets keeps more of its
// state in registers.
template <bool kOffsets>
COEXPLORE_TARGET_AVX2 void run_grid_walks4_avx2(const GridWalk* const (&w)[4], int64_t* idx, double* t,
                                                double* d2, size_t (&count)[4]) {
  const simd::i64x4 n = run_walks<simd::f64x4, kOffsets>(w, idx, t, d2, 4);
  for (int k = 0; k < 4; ++k) count[k] = static_cast<size_t>(n[k]);
}

}  // namespace

GridWalk make_grid_walk(const GridGeometry& g, const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                        const CellIndex& ref) {
  const CellIndex last = g.cell_of(end);
  return begin_voxel_walk(g, g.cell_of(start), start, end - start, &last, ref);
}

size_t run_grid_walk(const GridWalk& w, int64_t* idx, double* t, double* d2, size_t stride) {
  const GridWalk* const one[1] = {&w};
  const int64_t n = d2 != nullptr ? run_walks<double, true>(one, idx, t, d2, stride)
                                  : run_walks<double, false>(one, idx, t, d2, stride);
  return static_cast<size_t>(n);
}

void run_grid_walks4(const GridWalk* const (&w)[4], int64_t* idx, double* t, double* d2, size_t (&count)[4]) {
  if (simd::use_avx2()) {
    if (d2 != nullptr) {
      run_grid_walks4_avx2<true>(w, idx, t, d2, count);
    } else {
      run_grid_walks4_avx2<false>(w, idx, t, d2, count);
    }
    return;
  }
  for (size_t k = 0; k < 4; ++k) count[k] = run_grid_walk(*w[k], idx + k, t + k, d2 ? d2 + k : nullptr, 4);
}

}  // namespace coexplore
