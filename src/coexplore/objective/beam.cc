#include "coexplore/objective/beam.h"

#include "coexplore/objective/fast_exp.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace coexplore {

double beam_csqmi(std::span<const double> o, std::span<const double> mu_in, double max_range,
                  double sigma, double band_sigmas, CsqmiScratch& s) {
  const size_t c = o.size();
  if (c == 0) return 0.0;
  const size_t n = c + 1;  // events e_1..e_C, then e_0 (no hit) at max range
  if (s.p.size() < n) {
    s.p.resize(n);
    s.w.resize(n);
    s.q.resize(n);
    s.mu.resize(n);
  }
  double* p = s.p.data();
  double* w = s.w.data();
  double* q = s.q.data();
  double* mu = s.mu.data();
  // p(e_i) = o_i prod_{j<i} (1 - o_j); p(e_0) = prod (1 - o_j).
  double free_so_far = 1.0;
  for (size_t i = 0; i < c; ++i) {
    const double oi = o[i];
    p[i] = oi * free_so_far;
    free_so_far *= 1.0 - oi;
    q[i] = oi * oi + (1.0 - oi) * (1.0 - oi);
    mu[i] = mu_in[i];
  }
  p[c] = free_so_far;
  mu[c] = max_range;
  // w_i = p(e_i)^2 prod_{j>i} q_j; w_0 = p(e_0)^2. Diagonal sums on the way.
  w[c] = p[c] * p[c];
  double s1 = w[c], s2 = p[c] * p[c], s3 = p[c] * w[c];
  double q_suffix = 1.0;
  for (size_t i = c; i-- > 0;) {
    w[i] = p[i] * p[i] * q_suffix;
    q_suffix *= q[i];
    s1 += w[i];
    s2 += p[i] * p[i];
    s3 += p[i] * w[i];
  }
  const double q_all = q_suffix;
  // Off-diagonal pairs j < l, both orders at once; K relative to K(0) because
  // K(0) cancels between the three terms: I = log2(S1 * Qall * S2 / S3^2).
  const double inv4s2 = 1.0 / (4.0 * sigma * sigma);
  double s2_off = 0.0, s3_off = 0.0;
  if (band_sigmas * band_sigmas * 0.25 < detail::ExpTable::kMax) {  // band <= 8 sigma: argument < 16
    // For each j, the partner range l in (j, end) within the band (end never
    // decreases with j, mu being sorted), then A = sum_l p_l K and B = sum_l
    // w_l K, so that a pair costs one kernel value and two multiply-adds.
    const double cut = band_sigmas * sigma;
    size_t end = 1;
    for (size_t j = 0; j + 1 < n; ++j) {
      const double mj = mu[j];
      if (end <= j) end = j + 1;
      while (end < n && mu[end] - mj <= cut) ++end;
      double a = 0.0, b = 0.0;
      for (size_t l = j + 1; l < end; ++l) {
        const double dx = mu[l] - mj;
        const double k = detail::exp_neg_band(dx * dx * inv4s2);
        a += p[l] * k;
        b += w[l] * k;
      }
      s2_off += p[j] * a;
      s3_off += p[j] * b + w[j] * a;
    }
  } else if (std::isfinite(band_sigmas) && band_sigmas <= 50.0) {  // kernel argument <= 625
    const double cut = band_sigmas * sigma;
    for (size_t j = 0; j + 1 < n; ++j) {
      const double pj = p[j], wj = w[j], mj = mu[j];
      for (size_t l = j + 1; l < n; ++l) {
        const double dx = mu[l] - mj;
        if (dx > cut) break;
        const double k = detail::exp_neg(dx * dx * inv4s2);
        s2_off += pj * p[l] * k;
        s3_off += (pj * w[l] + p[l] * wj) * k;
      }
    }
  } else {  // band off: every pair, with the library exp
    for (size_t j = 0; j + 1 < n; ++j) {
      const double pj = p[j], wj = w[j], mj = mu[j];
      for (size_t l = j + 1; l < n; ++l) {
        const double dx = mu[l] - mj;
        const double k = std::exp(-dx * dx * inv4s2);
        s2_off += pj * p[l] * k;
        s3_off += (pj * w[l] + p[l] * wj) * k;
      }
    }
  }
  s2 += 2.0 * s2_off;
  s3 += s3_off;
  return std::log2(s1 * q_all * s2 / (s3 * s3));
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
