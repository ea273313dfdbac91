#pragma once
// Shannon entropy of a binary occupancy variable, in bits.

#include <cmath>

namespace coexplore {

/// H(p) = -p log2 p - (1-p) log2 (1-p), with H(0) = H(1) = 0.
inline double binary_entropy(double p) {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p));
}

/// The same entropy from a log-odds value, stable for large |l|:
/// H = [ln(1 + e^-|l|) + |l| e^-|l| / (1 + e^-|l|)] / ln 2.
inline double binary_entropy_log_odds(double l) {
  const double a = std::fabs(l);
  const double e = std::exp(-a);
  return (std::log1p(e) + a * e / (1.0 + e)) / M_LN2;
}

/// Probability from log-odds.
inline double probability_from_log_odds(double l) { return 1.0 / (1.0 + std::exp(-l)); }
/// Log-odds from probability; p must be in (0, 1).
inline double log_odds_from_probability(double p) { return std::log(p / (1.0 - p)); }

}  // namespace coexplore
