#include "coexplore/objective/rays.h"

#include "coexplore/base/simd.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace coexplore {

RayPattern camera_ray_pattern(double hfov, double vfov, double spacing) {
  if (!(hfov > 0 && hfov < M_PI && vfov > 0 && vfov < M_PI)) {
    throw std::invalid_argument(fmt::format("field of view must be in (0, pi), got {} x {}", hfov, vfov));
  }
  if (!(spacing > 0 && std::isfinite(spacing))) {
    throw std::invalid_argument(fmt::format("ray spacing must be positive, got {}", spacing));
  }
  const int nh = std::max(1, static_cast<int>(std::ceil(hfov / spacing - 1e-9)));
  const int nv = std::max(1, static_cast<int>(std::ceil(vfov / spacing - 1e-9)));
  RayPattern r;
  r.directions.reserve(static_cast<size_t>(nh) * nv);
  for (int iv = 0; iv < nv; ++iv) {
    const double b = -0.5 * vfov + (iv + 0.5) * vfov / nv;
    for (int ih = 0; ih < nh; ++ih) {
      const double a = -0.5 * hfov + (ih + 0.5) * hfov / nh;
      r.directions.push_back(Eigen::Vector3d(std::tan(a), std::tan(b), 1.0).normalized());
    }
  }
  return r;
}

RayPattern planar_fan_pattern(int beams) {
  if (beams < 1) throw std::invalid_argument(fmt::format("beam count must be positive, got {}", beams));
  RayPattern r;
  r.world_frame = true;
  r.directions.reserve(beams);
  for (int k = 0; k < beams; ++k) {
    const double th = 2.0 * M_PI * (k + 0.5) / beams;
    r.directions.emplace_back(std::cos(th), std::sin(th), 0.0);
  }
  return r;
}

RayCaster::RayCaster(const GridGeometry& g, const Eigen::Vector3d& origin)
    : origin_(origin), lo_(g.min()), res_(g.resolution()) {
  if (!origin.allFinite() || !g.contains(origin)) {
    throw std::invalid_argument(
        fmt::format("ray origin ({}, {}, {}) is outside the map", origin.x(), origin.y(), origin.z()));
  }
  CellIndex c = g.cell_of(origin);
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(c[a], 0, g.dims()[a] - 1);
    cell_[a] = c[a];
    dims_[a] = g.dims()[a];
    stride_[a] = g.strides()[a];
  }
  index_ = g.linear(c);
}

void RayCaster::cast2(const Eigen::Vector3d& dir0, const Eigen::Vector3d& dir1, double max_range, RayCell* out0,
                      RayCell* out1, size_t& n0, size_t& n1) const {
  Walk w0 = start(dir0), w1 = start(dir1);
  const bool alive0 = leave_origin(w0, max_range), alive1 = leave_origin(w1, max_range);
#if defined(__SSE2__)
  if (alive0 && alive1) {
    // Lane 0 is ray 0, lane 1 ray 1; the same operations as walk(), as masks:
    // min(a, b) = a < b ? a : b is minpd, a "? dt : 0" is an and.
    __m128d tx = _mm_set_pd(w1.t[0], w0.t[0]), ty = _mm_set_pd(w1.t[1], w0.t[1]),
            tz = _mm_set_pd(w1.t[2], w0.t[2]);
    const __m128d dtx = _mm_set_pd(w1.dt[0], w0.dt[0]), dty = _mm_set_pd(w1.dt[1], w0.dt[1]),
                  dtz = _mm_set_pd(w1.dt[2], w0.dt[2]);
    const __m128i dix = _mm_set_epi64x(w1.di[0], w0.di[0]), diy = _mm_set_epi64x(w1.di[1], w0.di[1]),
                  diz = _mm_set_epi64x(w1.di[2], w0.di[2]);
    __m128i lx = _mm_set_epi64x(w1.left[0], w0.left[0]), ly = _mm_set_epi64x(w1.left[1], w0.left[1]),
            lz = _mm_set_epi64x(w1.left[2], w0.left[2]);
    __m128i idx = _mm_set_epi64x(w1.idx, w0.idx);
    __m128d t_enter = _mm_set_pd(w1.t_enter, w0.t_enter);
    const __m128d range = _mm_set1_pd(max_range), half = _mm_set1_pd(0.5);
    const __m128d all = _mm_castsi128_pd(_mm_set1_epi64x(-1));
    size_t n = 0;
    int done;
    for (;;) {
      const __m128d x_lt_y = _mm_cmplt_pd(tx, ty);
      const __m128d t_xy = _mm_min_pd(tx, ty);
      const __m128d xy_lt_z = _mm_cmplt_pd(t_xy, tz);
      const __m128d t_next = _mm_min_pd(t_xy, tz);
      const __m128i mu = _mm_castpd_si128(_mm_mul_pd(half, _mm_add_pd(t_enter, _mm_min_pd(t_next, range))));
      static_assert(sizeof(RayCell) == 16);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out0 + n), _mm_unpacklo_epi64(idx, mu));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out1 + n), _mm_unpackhi_epi64(idx, mu));
      ++n;
      const __m128d ax = _mm_and_pd(xy_lt_z, x_lt_y), ay = _mm_andnot_pd(x_lt_y, xy_lt_z),
                    az = _mm_andnot_pd(xy_lt_z, all);
      const __m128i iax = _mm_castpd_si128(ax), iay = _mm_castpd_si128(ay), iaz = _mm_castpd_si128(az);
      // A chosen axis's count goes 0 -> -1 when the next cell is outside the grid.
      lx = _mm_add_epi64(lx, iax);
      ly = _mm_add_epi64(ly, iay);
      lz = _mm_add_epi64(lz, iaz);
      const __m128d outside = _mm_castsi128_pd(_mm_or_si128(lx, _mm_or_si128(ly, lz)));
      done = _mm_movemask_pd(_mm_or_pd(_mm_cmpge_pd(t_next, range), outside));
      idx = _mm_add_epi64(idx, _mm_or_si128(_mm_and_si128(iax, dix),
                                            _mm_or_si128(_mm_and_si128(iay, diy), _mm_and_si128(iaz, diz))));
      tx = _mm_add_pd(tx, _mm_and_pd(ax, dtx));
      ty = _mm_add_pd(ty, _mm_and_pd(ay, dty));
      tz = _mm_add_pd(tz, _mm_and_pd(az, dtz));
      t_enter = t_next;
      if (done) break;
    }
    // A ray still inside continues alone from its stepped state.
    alignas(16) double t[3][2], te[2];
    alignas(16) int64_t l[3][2], ix[2];
    _mm_store_pd(t[0], tx);
    _mm_store_pd(t[1], ty);
    _mm_store_pd(t[2], tz);
    _mm_store_pd(te, t_enter);
    _mm_store_si128(reinterpret_cast<__m128i*>(l[0]), lx);
    _mm_store_si128(reinterpret_cast<__m128i*>(l[1]), ly);
    _mm_store_si128(reinterpret_cast<__m128i*>(l[2]), lz);
    _mm_store_si128(reinterpret_cast<__m128i*>(ix), idx);
    Walk* w[2] = {&w0, &w1};
    RayCell* out[2] = {out0, out1};
    size_t* count[2] = {&n0, &n1};
    for (int k = 0; k < 2; ++k) {
      if (done & (1 << k)) {
        *count[k] = n;
        continue;
      }
      for (int a = 0; a < 3; ++a) {
        w[k]->t[a] = t[a][k];
        w[k]->left[a] = l[a][k];
      }
      w[k]->idx = ix[k];
      w[k]->t_enter = te[k];
      *count[k] = walk(*w[k], max_range, out[k], n);
    }
    return;
  }
#endif
  n0 = alive0 ? walk(w0, max_range, out0, 0) : 0;
  n1 = alive1 ? walk(w1, max_range, out1, 0) : 0;
}

void RayCaster::cast4(const Eigen::Vector3d (&dirs)[4], double max_range, int64_t* index, double* mu,
                      size_t (&count)[4]) const {
#if defined(__x86_64__) && !defined(__AVX2__)
  if (simd::use_avx2()) {
    Walk w[4];
    bool alive[4];
    for (int k = 0; k < 4; ++k) {
      w[k] = start(dirs[k]);
      alive[k] = leave_origin(w[k], max_range);
    }
    cast4_avx2(w, alive, max_range, index, mu, count);
    return;
  }
#endif
  // Two pairs through cast2, then interleaved.
  thread_local std::vector<RayCell> cells;
  const size_t cap = max_ray_cells(res_, max_range);
  if (cells.size() < 4 * cap) cells.resize(4 * cap);
  RayCell* out[4] = {cells.data(), cells.data() + cap, cells.data() + 2 * cap, cells.data() + 3 * cap};
  cast2(dirs[0], dirs[1], max_range, out[0], out[1], count[0], count[1]);
  cast2(dirs[2], dirs[3], max_range, out[2], out[3], count[2], count[3]);
  for (size_t k = 0; k < 4; ++k) {
    for (size_t i = 0; i < count[k]; ++i) {
      index[4 * i + k] = out[k][i].index;
      mu[4 * i + k] = out[k][i].mu;
    }
  }
}

#if defined(__x86_64__) && !defined(__AVX2__)
// Lane k is ray k; walk()'s operations as lane masks, as in cast2. A ray that
// ends stops counting but keeps stepping (its stores land past its last cell,
// inside the arrays) until all four have ended: the four rays of a pattern row
// are neighbours of nearly the same length, and one loop beat finishing the
// others alone.
[[gnu::target("avx2")]] void RayCaster::cast4_avx2(Walk (&w)[4], const bool (&alive)[4], double max_range,
                                                   int64_t* index, double* mu, size_t (&count)[4]) const {
  using simd::f64x4;
  using simd::i64x4;
  f64x4 tx, ty, tz, dtx, dty, dtz, t_enter;
  i64x4 dix, diy, diz, lx, ly, lz, idx, active;
  for (int k = 0; k < 4; ++k) {
    tx[k] = w[k].t[0];
    ty[k] = w[k].t[1];
    tz[k] = w[k].t[2];
    dtx[k] = w[k].dt[0];
    dty[k] = w[k].dt[1];
    dtz[k] = w[k].dt[2];
    dix[k] = w[k].di[0];
    diy[k] = w[k].di[1];
    diz[k] = w[k].di[2];
    lx[k] = w[k].left[0];
    ly[k] = w[k].left[1];
    lz[k] = w[k].left[2];
    idx[k] = w[k].idx;
    t_enter[k] = w[k].t_enter;
    active[k] = alive[k] ? -1 : 0;
  }
  i64x4 n_cells = {0, 0, 0, 0};
  const f64x4 range = {max_range, max_range, max_range, max_range};
  for (size_t n = 0; active[0] | active[1] | active[2] | active[3]; ++n) {
    const i64x4 x_lt_y = tx < ty;
    const f64x4 t_xy = x_lt_y ? tx : ty;
    const i64x4 xy_lt_z = t_xy < tz;
    const f64x4 t_next = xy_lt_z ? t_xy : tz;
    const f64x4 m = 0.5 * (t_enter + (t_next < range ? t_next : range));
    simd::store4(index + 4 * n, idx);
    simd::store4(mu + 4 * n, m);
    n_cells -= active;  // active lanes are -1
    const i64x4 ax = xy_lt_z & x_lt_y, ay = xy_lt_z & ~x_lt_y, az = ~xy_lt_z;
    // A chosen axis's count goes 0 -> -1 when the next cell is outside the grid.
    lx += ax;
    ly += ay;
    lz += az;
    active &= ~((t_next >= range) | ((lx | ly | lz) < 0));
    idx += (ax & dix) | (ay & diy) | (az & diz);
    tx += (f64x4)((i64x4)dtx & ax);
    ty += (f64x4)((i64x4)dty & ay);
    tz += (f64x4)((i64x4)dtz & az);
    t_enter = t_next;
  }
  for (int k = 0; k < 4; ++k) count[k] = static_cast<size_t>(n_cells[k]);
}
#endif

}  // namespace coexplore
