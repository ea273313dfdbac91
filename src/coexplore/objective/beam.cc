#include "coexplore/objective/beam.h"

#include "coexplore/objective/fast_exp.h"
#include "coexplore/base/simd.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace coexplore {

using detail::ExpTable;

namespace {

// The padding past the last event (kCsqmiPad entries, read by the four-lane
// pair loop): mu far beyond any band, p = v = 0.
constexpr size_t kPad = kCsqmiPad;
constexpr double kFarMu = 1e300;

// The band pair loop's kernel constants: K is exp_neg_band's table kernel
// relative to K(0), in table units (x = dx^2 / (4 sigma^2) * kPerUnit).
struct BandConstants {
  double cscale, x_max, cut;
  const double* table;
  BandConstants(double inv4s2, double cut_)
      : cscale(inv4s2 * ExpTable::kPerUnit),
        x_max(ExpTable::kMax * ExpTable::kPerUnit),
        cut(cut_),
        table(detail::kExpTable.t) {}
};

// The three sums of the CSQMI formula: S1 = sum v, S2 = sum p_j p_l K and
// S3 = sum p_j v_l K over all pairs (j, l), each unordered pair of j != l twice.
struct CsqmiSums {
  double s1 = 0.0, s2 = 0.0, s3 = 0.0;
};

// The diagonal terms of the sums in four lanes (S1, S2, S3 of j = l), then the
// off-diagonal ones over pairs j < l with mu_l - mu_j <= cut, in passes of one
// offset d = l - j each: A = sum p_j p_l K, B = sum (p_j v_l + v_j p_l) K. A
// pass has a fixed trip count (no data-dependent branch per pair, which
// mispredicted about once per cell) and steps four j at a time (Lanes::step).
// A pass scans only j in [lo, hi): a pair within the band at offset d + 1 is
// within it at offset d too (mu sorted), so after each pass lo and hi move
// inward past the j whose pair at the next offset is outside the band (a scan
// from either end), and the passes stop when none is left. Lanes past hi hold
// such pairs or padding and are masked to 0. Every Lanes type does the same
// operations on the same four lanes and sums them as (0 + 1) + (2 + 3), so
// every build and CPU gives the same bits (a test checks it).
template <class Lanes>
[[gnu::always_inline]] inline void band_passes(const double* p, const double* v, const double* mu, size_t n,
                                               const BandConstants& c, CsqmiSums& sums) {
  const Lanes lanes(c);
  // Diagonal terms (K(0) = 1 relative), four events at a time (padding adds 0).
  typename Lanes::Diagonal diag{};
  for (size_t i = 0; i < n; i += 4) lanes.diagonal(p, v, i, diag);
  Lanes::totals(diag, sums.s1, sums.s2, sums.s3);
  double a_total = 0.0, b_total = 0.0;
  size_t lo = 0, hi = n - 1;  // pass d = 1: pairs (j, j + 1), j < n - 1
  for (size_t d = 1; lo < hi; ++d) {
    typename Lanes::Sums pass{};
    for (size_t j = lo; j < hi; j += 4) lanes.step(p, v, mu, j, d, pass);
    a_total += Lanes::total_a(pass);
    b_total += Lanes::total_b(pass);
    // The next pass's range (mu past the last event is far: the padding).
    while (lo < hi && mu[lo + d + 1] - mu[lo] > c.cut) ++lo;
    while (hi > lo && mu[hi + d] - mu[hi - 1] > c.cut) --hi;
  }
  sums.s2 += 2.0 * a_total;
  sums.s3 += b_total;
}

// The four lanes as GCC vector extensions (simd.h): one AVX2 instruction per
// operation in band_sums_avx2, the target's own code where there is no dispatch.
using simd::f64x4;
using simd::i64x4;
using simd::load4;

struct VectorLanes {
  struct Sums {
    f64x4 a, b;
  };
  const BandConstants& c;
  explicit VectorLanes(const BandConstants& k) : c(k) {}
  [[gnu::always_inline]] void step(const double* p, const double* v, const double* mu, size_t j, size_t d,
                                   Sums& s) const {
    const f64x4 dx = load4(mu + j + d) - load4(mu + j);
    f64x4 x = dx * dx * c.cscale;
    x = x < c.x_max ? x : c.x_max;
    const f64x4 y = x + detail::kRoundMagic;
    const i64x4 k = (i64x4)y & 0xFFFF;
    const f64x4 r = x - (y - detail::kRoundMagic);
    // Estrin's scheme (exp_neg_band's polynomial, same grouping): the kernel's
    // critical path is this polynomial, and Horner's five dependent
    // multiply-subtracts would make it twice as long as the table load beside it.
    const f64x4 r2 = r * r;
    const f64x4 poly = (1.0 - r * detail::kBandC1) +
                       r2 * ((detail::kBandC2 - r * detail::kBandC3) + r2 * (detail::kBandC4 - r * detail::kBandC5));
    const f64x4 t = {c.table[k[0]], c.table[k[1]], c.table[k[2]], c.table[k[3]]};
    const f64x4 kern = (f64x4)((i64x4)(t * poly) & (dx <= c.cut));
    // The weights do not wait for the kernel: it is the last factor.
    const f64x4 pj = load4(p + j), pl = load4(p + j + d), vj = load4(v + j), vl = load4(v + j + d);
    s.a += (pj * pl) * kern;
    s.b += (pj * vl + vj * pl) * kern;
  }
  struct Diagonal {
    f64x4 s1, s2, s3;
  };
  [[gnu::always_inline]] void diagonal(const double* p, const double* v, size_t i, Diagonal& s) const {
    const f64x4 pi = load4(p + i), vi = load4(v + i);
    s.s1 += vi;
    s.s2 += pi * pi;
    s.s3 += pi * vi;
  }
  static double total(f64x4 x) { return (x[0] + x[1]) + (x[2] + x[3]); }
  static void totals(const Diagonal& s, double& s1, double& s2, double& s3) {
    s1 = total(s.s1);
    s2 = total(s.s2);
    s3 = total(s.s3);
  }
  static double total_a(const Sums& s) { return (s.a[0] + s.a[1]) + (s.a[2] + s.a[3]); }
  static double total_b(const Sums& s) { return (s.b[0] + s.b[1]) + (s.b[2] + s.b[3]); }
};

#if defined(__SSE2__)
// The same four lanes as two SSE2 halves: GCC's own lowering of VectorLanes to
// SSE2 goes through memory and runs at half the speed.
struct Sse2Lanes {
  struct Sums {
    __m128d a[2], b[2];
  };
  __m128d vc, vcut, vmax, vround, one, k1, k2, k3, k4, k5;
  __m128i low;
  const double* table;
  explicit Sse2Lanes(const BandConstants& c)
      : vc(_mm_set1_pd(c.cscale)),
        vcut(_mm_set1_pd(c.cut)),
        vmax(_mm_set1_pd(c.x_max)),
        vround(_mm_set1_pd(detail::kRoundMagic)),
        one(_mm_set1_pd(1.0)),
        k1(_mm_set1_pd(detail::kBandC1)),
        k2(_mm_set1_pd(detail::kBandC2)),
        k3(_mm_set1_pd(detail::kBandC3)),
        k4(_mm_set1_pd(detail::kBandC4)),
        k5(_mm_set1_pd(detail::kBandC5)),
        low(_mm_set1_epi64x(0xFFFF)),
        table(c.table) {}
  [[gnu::always_inline]] void half(const double* p, const double* v, const double* mu, size_t j, size_t d,
                                   __m128d& a, __m128d& b) const {
    const __m128d dx = _mm_sub_pd(_mm_loadu_pd(mu + j + d), _mm_loadu_pd(mu + j));
    const __m128d x = _mm_min_pd(_mm_mul_pd(_mm_mul_pd(dx, dx), vc), vmax);
    const __m128d y = _mm_add_pd(x, vround);
    const __m128i k = _mm_and_si128(_mm_castpd_si128(y), low);
    const __m128d r = _mm_sub_pd(x, _mm_sub_pd(y, vround));
    const __m128d r2 = _mm_mul_pd(r, r);
    const __m128d q0 = _mm_sub_pd(one, _mm_mul_pd(r, k1)), q1 = _mm_sub_pd(k2, _mm_mul_pd(r, k3)),
                  q2 = _mm_sub_pd(k4, _mm_mul_pd(r, k5));
    const __m128d poly = _mm_add_pd(q0, _mm_mul_pd(r2, _mm_add_pd(q1, _mm_mul_pd(r2, q2))));
    const int64_t k_lo = _mm_cvtsi128_si64(k), k_hi = _mm_cvtsi128_si64(_mm_unpackhi_epi64(k, k));
    const __m128d t = _mm_loadh_pd(_mm_load_sd(table + k_lo), table + k_hi);
    const __m128d kern = _mm_and_pd(_mm_mul_pd(t, poly), _mm_cmple_pd(dx, vcut));
    const __m128d pj = _mm_loadu_pd(p + j), pl = _mm_loadu_pd(p + j + d);
    const __m128d vj = _mm_loadu_pd(v + j), vl = _mm_loadu_pd(v + j + d);
    a = _mm_add_pd(a, _mm_mul_pd(_mm_mul_pd(pj, pl), kern));
    b = _mm_add_pd(b, _mm_mul_pd(_mm_add_pd(_mm_mul_pd(pj, vl), _mm_mul_pd(vj, pl)), kern));
  }
  [[gnu::always_inline]] void step(const double* p, const double* v, const double* mu, size_t j, size_t d,
                                   Sums& s) const {
    half(p, v, mu, j, d, s.a[0], s.b[0]);
    half(p, v, mu, j + 2, d, s.a[1], s.b[1]);
  }
  static double sum2(__m128d lo, __m128d hi) {
    alignas(16) double l[2], h[2];
    _mm_store_pd(l, lo);
    _mm_store_pd(h, hi);
    return (l[0] + l[1]) + (h[0] + h[1]);
  }
  struct Diagonal {
    __m128d s1[2], s2[2], s3[2];
  };
  [[gnu::always_inline]] void diagonal(const double* p, const double* v, size_t i, Diagonal& s) const {
    for (int h = 0; h < 2; ++h) {
      const __m128d pi = _mm_loadu_pd(p + i + 2 * h), vi = _mm_loadu_pd(v + i + 2 * h);
      s.s1[h] = _mm_add_pd(s.s1[h], vi);
      s.s2[h] = _mm_add_pd(s.s2[h], _mm_mul_pd(pi, pi));
      s.s3[h] = _mm_add_pd(s.s3[h], _mm_mul_pd(pi, vi));
    }
  }
  static void totals(const Diagonal& s, double& s1, double& s2, double& s3) {
    s1 = sum2(s.s1[0], s.s1[1]);
    s2 = sum2(s.s2[0], s.s2[1]);
    s3 = sum2(s.s3[0], s.s3[1]);
  }
  static double total_a(const Sums& s) { return sum2(s.a[0], s.a[1]); }
  static double total_b(const Sums& s) { return sum2(s.b[0], s.b[1]); }
};
#endif

#if COEXPLORE_DISPATCH_AVX2
// VectorLanes compiled for AVX2 and chosen at run time: the same bits as Sse2Lanes.
[[gnu::target("avx2")]] void band_sums_avx2(const double* p, const double* v, const double* mu, size_t n,
                                            const BandConstants& c, CsqmiSums& sums) {
  band_passes<VectorLanes>(p, v, mu, n, c, sums);
}
#endif

// The three sums with the band kernel (band below 8 sigma).
CsqmiSums band_sums(const double* p, const double* v, const double* mu, size_t n, double inv4s2, double cut) {
  const BandConstants c(inv4s2, cut);
  CsqmiSums sums;
#if COEXPLORE_DISPATCH_AVX2
  if (simd::use_avx2()) {
    band_sums_avx2(p, v, mu, n, c, sums);
  } else {
    band_passes<Sse2Lanes>(p, v, mu, n, c, sums);
  }
#else
  band_passes<VectorLanes>(p, v, mu, n, c, sums);
#endif
  return sums;
}

}  // namespace

namespace {

// The same sums over every pair within `cut` (infinite: every pair) with an
// accurate exponential, for bands too wide for the table (> 8 sigma).
template <class Exp>
void wide_pair_sums(const double* p, const double* v, const double* mu, size_t n, double inv4s2, double cut,
                    Exp exp_neg_x, double& sum_a, double& sum_b) {
  double a = 0.0, b = 0.0;
  for (size_t j = 0; j + 1 < n; ++j) {
    const double pj = p[j], vj = v[j], mj = mu[j];
    for (size_t l = j + 1; l < n; ++l) {
      const double dx = mu[l] - mj;
      if (dx > cut) break;
      const double k = exp_neg_x(dx * dx * inv4s2);
      a += pj * p[l] * k;
      b += (pj * v[l] + p[l] * vj) * k;
    }
  }
  sum_a = a;
  sum_b = b;
}

}  // namespace

double csqmi_finish(CsqmiBeam beam, double max_range, double sigma, double band_sigmas) {
  if (beam.n == 0) return 0.0;
  double* p = beam.p;
  double* v = beam.v;
  double* mu = beam.mu;
  // e_0: p = F_C, v = G_C, at max range; then the padding.
  const size_t n = beam.n + 1;
  p[n - 1] = beam.free;
  v[n - 1] = beam.g;
  mu[n - 1] = max_range;
  for (size_t i = n; i < n + kPad; ++i) {
    p[i] = 0.0;
    v[i] = 0.0;
    mu[i] = kFarMu;
  }
  // K relative to K(0) because K(0) cancels between the three terms; so does
  // Q_all (w = Q_all v): I = log2(S1 * Qall * S2 / S3^2) = log2(sum v * S2 / S3'^2).
  const double inv4s2 = 1.0 / (4.0 * sigma * sigma);
  if (band_sigmas * band_sigmas * 0.25 < ExpTable::kMax) {  // band < 8 sigma: argument < 16
    const CsqmiSums sums = band_sums(p, v, mu, n, inv4s2, band_sigmas * sigma);
    return std::log2(sums.s1 * sums.s2 / (sums.s3 * sums.s3));
  }
  double s1 = 0.0, s2 = 0.0, s3 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    s1 += v[i];
    s2 += p[i] * p[i];
    s3 += p[i] * v[i];
  }
  double off_a = 0.0, off_b = 0.0;
  if (std::isfinite(band_sigmas) && band_sigmas <= 50.0) {  // kernel argument <= 625
    wide_pair_sums(p, v, mu, n, inv4s2, band_sigmas * sigma, detail::exp_neg, off_a, off_b);
  } else {  // band off: every pair, with the library exp
    wide_pair_sums(p, v, mu, n, inv4s2, std::numeric_limits<double>::infinity(),
                   [](double x) { return std::exp(-x); }, off_a, off_b);
  }
  s2 += 2.0 * off_a;
  s3 += off_b;
  return std::log2(s1 * s2 / (s3 * s3));
}

double beam_csqmi(std::span<const double> o, std::span<const double> mu, double max_range, double sigma,
                  double band_sigmas, CsqmiScratch& scratch) {
  CsqmiBeam beam = csqmi_begin(scratch, o.size());
  for (size_t i = 0; i < o.size(); ++i) beam.add(o[i], csqmi_cell_factors(o[i]), mu[i]);
  return csqmi_finish(beam, max_range, sigma, band_sigmas);
}

OaviTerms beam_oavi(std::span<const OaviCell> cells, double alpha_roi, double alpha_pa, double d_max) {
  OaviTerms t;
  double pv = 1.0;
  for (const OaviCell& cell : cells) {
    const double ua = cell.entropy * pv;
    pv *= 1.0 - cell.o;
    const double iroi = oavi_roi_weight(cell.roi, alpha_roi);
    const double ipa = oavi_proximity_weight(cell.observed, cell.distance, d_max, alpha_pa);
    t.uncertainty += ua;
    t.roi += iroi;
    t.proximity += ipa;
    t.oavi += ua * iroi * ipa;
  }
  return t;
}

}  // namespace coexplore
