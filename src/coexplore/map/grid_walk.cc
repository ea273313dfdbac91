#include "coexplore/map/grid_walk.h"

#include <cstdlib>
#include <limits>

#include "coexplore/base/simd.h"

namespace coexplore {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

GridWalk make_grid_walk(const GridGeometry& g, const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                        const CellIndex& ref) {
  const Eigen::Vector3d d = end - start;
  const CellIndex c = g.cell_of(start);
  const CellIndex last = g.cell_of(end);
  const double res = g.resolution();
  const auto strides = g.strides();
  GridWalk w;
  w.remaining = 0;
  for (int a = 0; a < 3; ++a) {
    w.off[a] = c[a] - ref[a];
    w.left[a] = std::abs(last[a] - c[a]);
    w.remaining += w.left[a];
    if (d[a] > 0.0) {
      w.step[a] = 1;
      w.t[a] = (g.min()[a] + (c[a] + 1) * res - start[a]) / d[a];
      w.dt[a] = res / d[a];
    } else if (d[a] < 0.0) {
      w.step[a] = -1;
      w.t[a] = (g.min()[a] + c[a] * res - start[a]) / d[a];
      w.dt[a] = -res / d[a];
    } else {
      w.step[a] = 0;
      w.t[a] = kInf;
      w.dt[a] = kInf;
    }
    if (w.left[a] == 0) w.t[a] = kInf;
    w.idx_step[a] = w.step[a] * strides[a];
  }
  w.idx = g.linear(c);
  return w;
}

size_t run_grid_walk(const GridWalk& w, int64_t* idx_out, double* t_out, double* d2_out, size_t stride) {
  int64_t idx = w.idx;
  int ox = w.off[0], oy = w.off[1], oz = w.off[2];
  size_t n = 0;
  idx_out[0] = idx;
  t_out[0] = 0.0;
  if (d2_out) d2_out[0] = double(ox * ox + oy * oy + oz * oz);
  ++n;
  // Scalars, and the axis choice as conditional moves: the choice is
  // unpredictable, so a branch per step costs more than computing all three.
  double tx = w.t[0], ty = w.t[1], tz = w.t[2];
  const double dx = w.dt[0], dy = w.dt[1], dz = w.dt[2];
  int lx = w.left[0], ly = w.left[1], lz = w.left[2];
  for (int remaining = w.remaining; remaining > 0; --remaining) {
    // The same choice as traverse_segment: (x < y) ? (x < z ? x : z) : (y < z ? y : z).
    const bool xy = tx < ty;
    const bool ax = xy & (tx < tz);
    const bool ay = !xy & (ty < tz);
    const bool az = !(ax | ay);
    const double t_enter = ax ? tx : ay ? ty : tz;
    if (t_enter == kInf) break;  // as traverse_segment (denormal directions only)
    idx += ax ? w.idx_step[0] : ay ? w.idx_step[1] : w.idx_step[2];
    ox += ax ? w.step[0] : 0;
    oy += ay ? w.step[1] : 0;
    oz += az ? w.step[2] : 0;
    lx -= ax;
    ly -= ay;
    lz -= az;
    tx = ax ? (lx == 0 ? kInf : tx + dx) : tx;
    ty = ay ? (ly == 0 ? kInf : ty + dy) : ty;
    tz = az ? (lz == 0 ? kInf : tz + dz) : tz;
    idx_out[n * stride] = idx;
    t_out[n * stride] = t_enter;
    if (d2_out) d2_out[n * stride] = double(ox * ox + oy * oy + oz * oz);
    ++n;
  }
  return n;
}

#if defined(__x86_64__) && !defined(__AVX2__)
namespace {

// run_grid_walk on four lanes: its operations as lane masks. A walk that has
// ended keeps stepping (its stores land past its last cell, inside the arrays)
// until all four have ended; it stops counting. Offsets are exact small
// integers held in doubles, so d2 is the same value as the scalar int product.
template <bool kOffsets>
[[gnu::target("avx2")]] void run_grid_walks4_avx2(const GridWalk* const (&w)[4], int64_t* idx_out, double* t_out,
                                                  double* d2_out, size_t (&count)[4]) {
  using simd::f64x4;
  using simd::i64x4;
  f64x4 tx, ty, tz, dtx, dty, dtz, ox, oy, oz, sx, sy, sz;
  i64x4 idx, ix, iy, iz, lx, ly, lz;
  for (int k = 0; k < 4; ++k) {
    tx[k] = w[k]->t[0];
    ty[k] = w[k]->t[1];
    tz[k] = w[k]->t[2];
    dtx[k] = w[k]->dt[0];
    dty[k] = w[k]->dt[1];
    dtz[k] = w[k]->dt[2];
    ox[k] = w[k]->off[0];
    oy[k] = w[k]->off[1];
    oz[k] = w[k]->off[2];
    sx[k] = w[k]->step[0];
    sy[k] = w[k]->step[1];
    sz[k] = w[k]->step[2];
    idx[k] = w[k]->idx;
    ix[k] = w[k]->idx_step[0];
    iy[k] = w[k]->idx_step[1];
    iz[k] = w[k]->idx_step[2];
    lx[k] = w[k]->left[0];
    ly[k] = w[k]->left[1];
    lz[k] = w[k]->left[2];
  }
  const f64x4 inf = {kInf, kInf, kInf, kInf}, zero = {0.0, 0.0, 0.0, 0.0};
  simd::store4(idx_out, idx);
  simd::store4(t_out, zero);
  if constexpr (kOffsets) simd::store4(d2_out, ox * ox + oy * oy + oz * oz);
  i64x4 n_cells = {1, 1, 1, 1};
  // remaining = lx + ly + lz (each step takes one crossing): none left when all are 0.
  i64x4 active = (lx | ly | lz) != 0;
  for (size_t n = 1; active[0] | active[1] | active[2] | active[3]; ++n) {
    const i64x4 xy = tx < ty;
    const i64x4 ax = xy & (tx < tz);
    const i64x4 ay = ~xy & (ty < tz);
    const i64x4 az = ~(ax | ay);
    const f64x4 t_enter = ax ? tx : ay ? ty : tz;
    active &= t_enter != inf;
    idx += (ax & ix) | (ay & iy) | (az & iz);
    if constexpr (kOffsets) {
      ox += ax ? sx : zero;
      oy += ay ? sy : zero;
      oz += az ? sz : zero;
    }
    lx += ax;  // masks are -1: a chosen axis counts down
    ly += ay;
    lz += az;
    tx = ax ? (lx == 0 ? inf : tx + dtx) : tx;
    ty = ay ? (ly == 0 ? inf : ty + dty) : ty;
    tz = az ? (lz == 0 ? inf : tz + dtz) : tz;
    simd::store4(idx_out + 4 * n, idx);
    simd::store4(t_out + 4 * n, t_enter);
    if constexpr (kOffsets) simd::store4(d2_out + 4 * n, ox * ox + oy * oy + oz * oz);
    n_cells -= active;
    active &= (lx | ly | lz) != 0;
  }
  for (int k = 0; k < 4; ++k) count[k] = static_cast<size_t>(n_cells[k]);
}

}  // namespace
#endif

void run_grid_walks4(const GridWalk* const (&w)[4], int64_t* idx, double* t, double* d2, size_t (&count)[4]) {
#if defined(__x86_64__) && !defined(__AVX2__)
  if (simd::use_avx2()) {
    if (d2 != nullptr) {
      run_grid_walks4_avx2<true>(w, idx, t, d2, count);
    } else {
      run_grid_walks4_avx2<false>(w, idx, t, d2, count);
    }
    return;
  }
#endif
  for (size_t k = 0; k < 4; ++k) count[k] = run_grid_walk(*w[k], idx + k, t + k, d2 ? d2 + k : nullptr, 4);
}

}  // namespace coexplore
