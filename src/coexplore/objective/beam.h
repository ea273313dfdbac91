#pragma once
// Per-beam information formulas: CSQMI (Charrow et al. 2015, METHOD.md
// §4.2-4.3) and the OAVI terms (paper section III-C, METHOD.md §6). A beam is the ordered
// list of cells a ray traverses, each with its occupancy probability o_i and
// its distance mu_i from the sensor along the ray (increasing).

#include <cstdint>
#include <span>
#include <vector>

namespace coexplore {

/// Reusable work arrays of a CSQMI beam, so that scoring allocates nothing per ray.
struct CsqmiScratch {
  std::vector<double> p, v, mu;
};

/// The per-cell factors of the forward CSQMI recursion: a = o^2 / q and
/// b = (1 - o)^2 / q with q = o^2 + (1 - o)^2 (a + b = 1).
struct CsqmiCellFactors {
  double a, b;
};

/// The factors of a cell of occupancy probability o in [0, 1].
inline CsqmiCellFactors csqmi_cell_factors(double o) {
  const double q = o * o + (1.0 - o) * (1.0 - o);
  return {o * o / q, (1.0 - o) * (1.0 - o) / q};
}

/// A CSQMI beam built cell by cell, front to back. With F_i = prod_{j<=i} (1 - o_j),
/// Q_i = prod_{j<=i} q_j and G_i = F_i^2 / Q_i, it keeps p(e_i) = o_i F_{i-1} and
/// v_i = w_i / Q_all = a_i G_{i-1} (v_0 = G_C for e_0), so no backward pass is
/// needed; Q_all cancels between the formula's three terms. G never exceeds 1.
struct CsqmiBeam {
  double* p = nullptr;
  double* v = nullptr;
  double* mu = nullptr;
  size_t n = 0;        ///< cells added so far
  double free = 1.0;   ///< F: probability that no cell so far is occupied
  double g = 1.0;      ///< G = F^2 / Q
  /// Appends a cell of occupancy o (factors f = csqmi_cell_factors(o)) at distance mu_i.
  void add(double o, CsqmiCellFactors f, double mu_i) {
    p[n] = o * free;
    v[n] = f.a * g;
    mu[n] = mu_i;
    ++n;
    free *= 1.0 - o;
    g *= f.b;
  }
};

/// Entries past a beam's last event that csqmi_finish's pair loop reads (padding).
inline constexpr size_t kCsqmiPad = 3;

/// Starts a beam of at most max_cells cells in `scratch` (grown if needed).
inline CsqmiBeam csqmi_begin(CsqmiScratch& scratch, size_t max_cells) {
  const size_t need = max_cells + 1 + kCsqmiPad;  // cells, e_0, padding
  if (scratch.p.size() < need || scratch.v.size() < need || scratch.mu.size() < need) {
    scratch.p.resize(need);
    scratch.v.resize(need);
    scratch.mu.resize(need);
  }
  CsqmiBeam b;
  b.p = scratch.p.data();
  b.v = scratch.v.data();
  b.mu = scratch.mu.data();
  return b;
}

/// CSQMI of the beam in bits (METHOD.md §4.2, see beam_csqmi); adds the
/// no-hit event e_0 at max_range (to the scratch arrays). An empty beam is 0.
/// The beam is taken by value so that the caller's beam never has its address
/// taken and its running products stay in registers while cells are added.
double csqmi_finish(CsqmiBeam beam, double max_range, double sigma, double band_sigmas);

/// CSQMI of one beam in bits, exactly the three-term formula of METHOD.md
/// §4.2 (events e_1..e_C and e_0 at mu_0 = max_range, kernel K of variance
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
