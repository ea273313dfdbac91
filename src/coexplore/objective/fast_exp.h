#pragma once
// Exponentials for the CSQMI kernel's inner loop, where a call to the library's
// exp dominates the time. Both are exact to about 1e-15 relative (tested).

#include <bit>
#include <cmath>
#include <cstdint>

namespace coexplore::detail {

// e^-x for 0 <= x <= 700, relative error ~1e-16: x = n ln2 - r with |r| <= ln2/2
// (ln2 split in two for exactness), e^r by its degree-13 Taylor polynomial,
// 2^-n from the exponent bits. Inlined in the pair loop, where glibc's exp and
// its call dominate the time.
/// e^-x for 0 <= x <= 700.
inline double exp_neg(double x) {
  constexpr double kLog2e = 1.4426950408889634, kLn2Hi = 0.693147180369123816490,
                   kLn2Lo = 1.90821492927058770002e-10;
  const double n = static_cast<double>(static_cast<int64_t>(x * kLog2e + 0.5));
  const double r = (n * kLn2Hi - x) + n * kLn2Lo;
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const uint64_t bits = static_cast<uint64_t>(1023 - static_cast<int64_t>(n)) << 52;
  return p * std::bit_cast<double>(bits);
}

// e^(-k/64) for k = 0 .. 1024 (0 <= k/64 <= 16), the table of exp_neg_band.
// 64 entries per unit (8 KB) stay in L1 beside the beam arrays and the
// log-odds memo, where a 256-per-unit table (32 KB) would fill L1 by itself
// and its misses cost more than the two multiply-adds of a degree-5 factor
// over a degree-3 one.
struct ExpTable {
  static constexpr int kPerUnit = 64;
  static constexpr double kMax = 16.0;
  double t[int(kMax) * kPerUnit + 1];
  ExpTable() {
    for (int k = 0; k <= int(kMax) * kPerUnit; ++k) t[k] = std::exp(-double(k) / kPerUnit);
  }
};
inline const ExpTable kExpTable;

/// 1.5 * 2^52: y = x + kRoundMagic rounds x (0 <= x < 2^51) to an integer held in y's low bits.
inline constexpr double kRoundMagic = 6755399441055744.0;
/// e^-(r/64) = 1 - kBandC1 r + kBandC2 r^2 - kBandC3 r^3 + kBandC4 r^4 - kBandC5 r^5 to fifth order in r.
inline constexpr double kBandC1 = 1.0 / 64.0, kBandC2 = 1.0 / (2.0 * 4096.0), kBandC3 = 1.0 / (6.0 * 262144.0),
                        kBandC4 = 1.0 / (24.0 * 16777216.0), kBandC5 = 1.0 / (120.0 * 1073741824.0);

// e^-x for 0 <= x <= 16 from ExpTable, k = 64 x rounded to nearest, and a
// degree-5 Taylor factor e^-r, |r| <= 1/128: truncation r^6/720 < 4e-16
// relative (tested). Rounding by adding 1.5 * 2^52 leaves k in the low mantissa
// bits, cheaper than two int/double conversions, and works the same on two
// SSE2 lanes. The CSQMI band loop's kernel.
/// e^-x for 0 <= x <= ExpTable::kMax, relative error below 1e-15.
inline double exp_neg_band(double x) {
  const double xs = x * ExpTable::kPerUnit;
  const double y = xs + kRoundMagic;
  const uint64_t k = std::bit_cast<uint64_t>(y) & 0xFFFF;
  const double r = xs - (y - kRoundMagic);
  // Estrin's grouping, as the two-lane loop evaluates it (same bits).
  const double r2 = r * r;
  const double p = (1.0 - r * kBandC1) + r2 * ((kBandC2 - r * kBandC3) + r2 * (kBandC4 - r * kBandC5));
  return kExpTable.t[k] * p;
}

}  // namespace coexplore::detail
