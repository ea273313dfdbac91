#include "coexplore/objective/beam.h"

#include "coexplore/objective/fast_exp.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace coexplore {

using detail::ExpTableFine;

namespace {

// The padding past the last event (kCsqmiPad entries, read by the two-lane
// pair loop): mu far beyond any band, p = v = 0.
constexpr size_t kPad = kCsqmiPad;
constexpr double kFarMu = 1e300;

// Off-diagonal sums over pairs j < l with mu_l - mu_j <= cut, in passes of one
// offset d = l - j each: A = sum p_j p_l K, B = sum (p_j v_l + v_j p_l) K. A
// pass has a fixed trip count (no data-dependent branch per pair, which
// mispredicted about once per cell). A pass scans only j in [lo, hi): a pair
// within the band at offset d + 1 is within it at offset d too (mu sorted), so
// after each pass lo and hi move inward past the j whose pair at the next
// offset is outside the band (a scan from either end; about 38% of the slots
// of full passes were outside the band), and the passes stop when none is
// left. K is exp_neg_band's table kernel relative to K(0); the argument is
// clamped so that pairs beyond the band index the table safely before being
// masked to 0 (the second lane of an odd range is such a pair, or padding).
void band_pair_sums(const double* p, const double* v, const double* mu, size_t n, double inv4s2, double cut,
                    double& sum_a, double& sum_b) {
  const double cscale = inv4s2 * ExpTableFine::kPerUnit;
  const double x_max = ExpTableFine::kMax * ExpTableFine::kPerUnit;
  const double* table = detail::kExpTableFine.t;
  double a_total = 0.0, b_total = 0.0;
#if defined(__SSE2__)
  // Two j per step (SSE2 is part of x86-64, so no extra flags).
  const __m128d vc = _mm_set1_pd(cscale), vcut = _mm_set1_pd(cut), vmax = _mm_set1_pd(x_max),
                vround = _mm_set1_pd(detail::kRoundMagic), one = _mm_set1_pd(1.0),
                k1 = _mm_set1_pd(detail::kBandC1), k2 = _mm_set1_pd(detail::kBandC2),
                k3 = _mm_set1_pd(detail::kBandC3), k4 = _mm_set1_pd(detail::kBandC4),
                k5 = _mm_set1_pd(detail::kBandC5);
  const __m128i low = _mm_set1_epi64x(0xFFFF);
#endif
  size_t lo = 0, hi = n - 1;  // pass d = 1: pairs (j, j + 1), j < n - 1
  for (size_t d = 1; lo < hi; ++d) {
#if defined(__SSE2__)
    __m128d a = _mm_setzero_pd(), b = _mm_setzero_pd();
    for (size_t j = lo; j < hi; j += 2) {
      const __m128d mj = _mm_loadu_pd(mu + j);
      const __m128d dx = _mm_sub_pd(_mm_loadu_pd(mu + j + d), mj);
      const __m128d x = _mm_min_pd(_mm_mul_pd(_mm_mul_pd(dx, dx), vc), vmax);
      const __m128d y = _mm_add_pd(x, vround);
      const __m128i k = _mm_and_si128(_mm_castpd_si128(y), low);
      const __m128d r = _mm_sub_pd(x, _mm_sub_pd(y, vround));
      // Estrin's scheme (exp_neg_band's polynomial, regrouped): the kernel's
      // critical path is this polynomial, and Horner's five dependent
      // multiply-subtracts were twice as long as the table load beside it.
      const __m128d r2 = _mm_mul_pd(r, r);
      const __m128d q0 = _mm_sub_pd(one, _mm_mul_pd(r, k1)), q1 = _mm_sub_pd(k2, _mm_mul_pd(r, k3)),
                    q2 = _mm_sub_pd(k4, _mm_mul_pd(r, k5));
      const __m128d poly = _mm_add_pd(q0, _mm_mul_pd(r2, _mm_add_pd(q1, _mm_mul_pd(r2, q2))));
      const int64_t k_lo = _mm_cvtsi128_si64(k), k_hi = _mm_cvtsi128_si64(_mm_unpackhi_epi64(k, k));
      const __m128d t = _mm_loadh_pd(_mm_load_sd(table + k_lo), table + k_hi);
      const __m128d kern = _mm_and_pd(_mm_mul_pd(t, poly), _mm_cmple_pd(dx, vcut));
      // The weights do not wait for the kernel: it is the last factor.
      const __m128d pj = _mm_loadu_pd(p + j), pl = _mm_loadu_pd(p + j + d);
      const __m128d vj = _mm_loadu_pd(v + j), vl = _mm_loadu_pd(v + j + d);
      const __m128d pp = _mm_mul_pd(pj, pl), pv = _mm_add_pd(_mm_mul_pd(pj, vl), _mm_mul_pd(vj, pl));
      a = _mm_add_pd(a, _mm_mul_pd(pp, kern));
      b = _mm_add_pd(b, _mm_mul_pd(pv, kern));
    }
    alignas(16) double la[2], lb[2];
    _mm_store_pd(la, a);
    _mm_store_pd(lb, b);
    a_total += la[0] + la[1];
    b_total += lb[0] + lb[1];
#else
    double a = 0.0, b = 0.0;
    for (size_t j = lo; j < hi; ++j) {
      const double dx = mu[j + d] - mu[j];
      const double kern = dx <= cut ? detail::exp_neg_band(std::min(dx * dx * inv4s2, ExpTableFine::kMax)) : 0.0;
      a += p[j] * p[j + d] * kern;
      b += (p[j] * v[j + d] + v[j] * p[j + d]) * kern;
    }
    a_total += a;
    b_total += b;
#endif
    // The next pass's range (mu past the last event is far: the padding).
    while (lo < hi && mu[lo + d + 1] - mu[lo] > cut) ++lo;
    while (hi > lo && mu[hi + d] - mu[hi - 1] > cut) --hi;
  }
  sum_a = a_total;
  sum_b = b_total;
}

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
  // Diagonal terms (K(0) = 1 relative).
  double s1 = 0.0, s2 = 0.0, s3 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    s1 += v[i];
    s2 += p[i] * p[i];
    s3 += p[i] * v[i];
  }
  // K relative to K(0) because K(0) cancels between the three terms; so does
  // Q_all (w = Q_all v): I = log2(S1 * Qall * S2 / S3^2) = log2(sum v * S2 / S3'^2).
  const double inv4s2 = 1.0 / (4.0 * sigma * sigma);
  double off_a = 0.0, off_b = 0.0;
  if (band_sigmas * band_sigmas * 0.25 < ExpTableFine::kMax) {  // band < 8 sigma: argument < 16
    band_pair_sums(p, v, mu, n, inv4s2, band_sigmas * sigma, off_a, off_b);
  } else if (std::isfinite(band_sigmas) && band_sigmas <= 50.0) {  // kernel argument <= 625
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
