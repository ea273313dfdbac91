#pragma once
// Per-beam information formulas: CSQMI (Charrow et al. 2015, method.md
// section 4) and the OAVI terms (paper section III-C). A beam is the ordered
// list of cells a ray traverses, each with its occupancy probability o_i and
// its distance mu_i from the sensor along the ray (increasing).

#include <cstdint>
#include <span>
#include <vector>

namespace coexplore {

/// Reusable work arrays of beam_csqmi, so that scoring allocates nothing per ray.
struct CsqmiScratch {
  std::vector<double> p, w, q, mu;
};

/// CSQMI of one beam in bits, exactly the three-term formula of method.md
/// section 4 (events e_1..e_C and e_0 at mu_0 = max_range, kernel K of variance
/// 2 sigma^2). With band_sigmas finite, K is taken as 0 for |x| > band_sigmas *
/// sigma (cost O(C * band)); +infinity evaluates every pair. An empty beam is 0.
/// Requires mu sorted ascending and <= max_range, o in [0, 1].
double beam_csqmi(std::span<const double> o, std::span<const double> mu, double max_range,
                  double sigma, double band_sigmas, CsqmiScratch& scratch);

/// One cell of an OAVI ray.
struct OaviCell {
  double o;         ///< occupancy probability
  double entropy;   ///< H(o) in bits (passed in: it is cheaper from log-odds)
  bool roi;         ///< inside the human's region of interest
  bool observed;    ///< updated at least once (else unknown)
  double distance;  ///< d_i, distance to the nearest observed obstacle (m)
};

/// The OAVI value of one ray and the sums of its three terms over the ray's cells.
struct OaviTerms {
  double oavi = 0.0;         ///< sum_i I_UA(i) * I_ROI(i) * I_PA(i)
  double uncertainty = 0.0;  ///< sum_i I_UA(i) = sum_i H(o_i) P_V(i)
  double roi = 0.0;          ///< sum_i I_ROI(i)
  double proximity = 0.0;    ///< sum_i I_PA(i)
  OaviTerms& operator+=(const OaviTerms& t) {
    oavi += t.oavi;
    uncertainty += t.uncertainty;
    roi += t.roi;
    proximity += t.proximity;
    return *this;
  }
};

/// OAVI per-cell weights I_ROI and I_PA (paper eqs. for I_ROI and I_PA).
inline double oavi_roi_weight(bool roi, double alpha_roi) { return roi ? 1.0 : alpha_roi; }
inline double oavi_proximity_weight(bool observed, double distance, double d_max, double alpha_pa) {
  return (!observed && distance <= d_max) ? d_max - distance : alpha_pa;
}

/// OAVI of one ray: P_V starts at 1; per cell I_UA = H(o) P_V, then P_V *= (1 - o).
OaviTerms beam_oavi(std::span<const OaviCell> cells, double alpha_roi, double alpha_pa, double d_max);

}  // namespace coexplore
