// The beam CSQMI against the Cauchy-Schwarz QMI computed from its definition by
// enumerating all 2^C maps, and the band approximation's error.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "coexplore/objective/beam.h"
#include "coexplore/objective/fast_exp.h"
#include "coexplore/base/simd.h"

namespace coexplore {
namespace {

double normal_pdf(double x, double mean, double sigma) {
  const double z = (x - mean) / sigma;
  return std::exp(-0.5 * z * z) / (sigma * std::sqrt(2.0 * M_PI));
}

// I_CS(m; z) = log2( int sum_m p(m,z)^2 dz * int sum_m p(m)^2 p(z)^2 dz )
//            - 2 log2( int sum_m p(m,z) p(m) p(z) dz ),
// with p(m) = prod of independent cells, p(z | m) = N(mu of m's first occupied
// cell (max range if none), sigma^2). The z integrals use the trapezoid rule on
// a fine grid (spectrally accurate for these Gaussian mixtures).
double brute_force_csqmi(const std::vector<double>& o, const std::vector<double>& mu, double max_range,
                         double sigma) {
  const size_t c = o.size();
  const size_t maps = size_t(1) << c;
  std::vector<double> pm(maps), zm(maps);
  for (size_t m = 0; m < maps; ++m) {
    double p = 1.0;
    double z = max_range;
    bool found = false;
    for (size_t i = 0; i < c; ++i) {
      const bool occ = (m >> i) & 1;
      p *= occ ? o[i] : 1.0 - o[i];
      if (occ && !found) {
        z = mu[i];
        found = true;
      }
    }
    pm[m] = p;
    zm[m] = z;
  }
  const double lo = -12.0 * sigma, hi = max_range + 12.0 * sigma;
  const double h = sigma / 8.0;
  const int steps = static_cast<int>(std::ceil((hi - lo) / h));
  double a = 0, b = 0, cc = 0, sum_p2 = 0;
  for (size_t m = 0; m < maps; ++m) sum_p2 += pm[m] * pm[m];
  for (int k = 0; k <= steps; ++k) {
    const double z = lo + k * (hi - lo) / steps;
    const double wt = (k == 0 || k == steps) ? 0.5 : 1.0;
    double pz = 0, joint2 = 0, cross = 0;
    for (size_t m = 0; m < maps; ++m) {
      const double g = normal_pdf(z, zm[m], sigma);
      pz += pm[m] * g;              // p(z)
      joint2 += pm[m] * pm[m] * g * g;  // sum_m p(m, z)^2
      cross += pm[m] * pm[m] * g;   // sum_m p(m, z) p(m), times p(z) below
    }
    a += wt * joint2;
    b += wt * sum_p2 * pz * pz;
    cc += wt * cross * pz;
  }
  const double dz = (hi - lo) / steps;
  return std::log2(a * dz * b * dz) - 2.0 * std::log2(cc * dz);
}

struct RandomBeam {
  std::vector<double> o, mu;
  double max_range;
};

RandomBeam random_beam(std::mt19937_64& rng, size_t c, double sigma) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomBeam b;
  double m = 0.0;
  for (size_t i = 0; i < c; ++i) {
    // Mix of unknown, free-ish and occupied-ish cells; spacings from 0.2 to 3 sigma.
    const double r = u(rng);
    b.o.push_back(r < 0.3 ? 0.5 : r < 0.6 ? 0.03 + 0.2 * u(rng) : 0.03 + 0.94 * u(rng));
    m += sigma * (0.2 + 2.8 * u(rng));
    b.mu.push_back(m);
  }
  b.max_range = m + sigma * (0.5 + u(rng));
  return b;
}

TEST(BeamCsqmi, MatchesBruteForceEnumerationWithBandOff) {
  std::mt19937_64 rng(20240601);
  const double sigma = 0.1;
  CsqmiScratch s;
  int checked = 0;
  for (size_t c = 1; c <= 12; ++c) {
    const int reps = c <= 8 ? 6 : 2;
    for (int r = 0; r < reps; ++r) {
      const RandomBeam b = random_beam(rng, c, sigma);
      const double ref = brute_force_csqmi(b.o, b.mu, b.max_range, sigma);
      const double got = beam_csqmi(b.o, b.mu, b.max_range, sigma, INFINITY, s);
      ASSERT_GT(ref, 0.0) << "C=" << c;
      EXPECT_LT(std::fabs(got - ref) / ref, 1e-9) << "C=" << c << " got " << got << " ref " << ref;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 8 * 6 + 4 * 2);
}

TEST(BeamCsqmi, HandComputedSingleUnknownCellFarFromMaxRange) {
  // One cell, o = 0.5, far (in sigmas) from max range: the kernel cross terms
  // vanish; p(e_1) = p(e_0) = 0.5, q_1 = 0.5, w_1 = 0.25 (empty product), w_0 = 0.25:
  // I = log2(S1 * Qall * S2 / S3^2) = log2(0.5 * 0.5 * 0.5 / 0.25^2) = 1 bit, the
  // cell's entropy: the reading tells the cell's state exactly.
  CsqmiScratch s;
  const std::vector<double> o{0.5}, mu{1.0};
  EXPECT_NEAR(beam_csqmi(o, mu, 100.0, 0.1, INFINITY, s), 1.0, 1e-12);
  EXPECT_NEAR(beam_csqmi(o, mu, 100.0, 0.1, 6.0, s), 1.0, 1e-12);
}

TEST(FastExp, MatchesTheLibraryExp) {
  double worst = 0;
  for (double x = 0; x <= 700; x += 0.0137) {
    worst = std::max(worst, std::fabs(detail::exp_neg(x) / std::exp(-x) - 1));
  }
  EXPECT_LT(worst, 1e-14);
  // The band loop's cheaper kernel: documented bound 1e-11 relative.
  double worst_band = 0;
  for (double x = 0; x < detail::ExpTable::kMax; x += 0.000731) {
    worst_band = std::max(worst_band, std::fabs(detail::exp_neg_band(x) / std::exp(-x) - 1));
  }
  EXPECT_LT(worst_band, 1e-11);
}

// The banded formula of METHOD.md §4.3 written plainly: every pair with |mu_l - mu_j|
// <= band * sigma, library exp, no reassociation.
double plain_banded_csqmi(const std::vector<double>& o, const std::vector<double>& mu_in, double max_range,
                          double sigma, double band) {
  const size_t c = o.size(), n = c + 1;
  std::vector<double> p(n), w(n), mu(mu_in);
  mu.push_back(max_range);
  double free_so_far = 1.0, q_all = 1.0;
  for (size_t i = 0; i < c; ++i) {
    p[i] = o[i] * free_so_far;
    free_so_far *= 1.0 - o[i];
  }
  p[c] = free_so_far;
  for (size_t i = 0; i < n; ++i) {
    double q = 1.0;
    for (size_t j = i + 1; j < c; ++j) q *= o[j] * o[j] + (1 - o[j]) * (1 - o[j]);
    w[i] = p[i] * p[i] * (i < c ? q : 1.0);
  }
  for (size_t i = 0; i < c; ++i) q_all *= o[i] * o[i] + (1 - o[i]) * (1 - o[i]);
  double s1 = 0, s2 = 0, s3 = 0;
  for (size_t j = 0; j < n; ++j) {
    s1 += w[j];
    for (size_t l = 0; l < n; ++l) {
      const double dx = mu[l] - mu[j];
      if (std::fabs(dx) > band * sigma) continue;
      const double k = std::exp(-dx * dx / (4 * sigma * sigma));
      s2 += p[j] * p[l] * k;
      s3 += p[j] * w[l] * k;
    }
  }
  return std::log2(s1 * q_all * s2 / (s3 * s3));
}

TEST(BeamCsqmi, FastBandPathMatchesThePlainBandedFormula) {
  // The band loop's reassociated sums and table kernel change the banded value
  // by rounding only: within 1e-9 relative on beams up to 60 cells.
  std::mt19937_64 rng(19);
  CsqmiScratch s;
  double worst = 0;
  for (size_t c : {1, 2, 5, 12, 30, 60}) {
    for (int r = 0; r < 20; ++r) {
      for (double band : {3.0, 6.0, 8.0}) {
        const RandomBeam b = random_beam(rng, c, 0.1);
        const double plain = plain_banded_csqmi(b.o, b.mu, b.max_range, 0.1, band);
        const double fast = beam_csqmi(b.o, b.mu, b.max_range, 0.1, band, s);
        worst = std::max(worst, std::fabs(fast - plain) / std::max(1e-300, std::fabs(plain)));
        EXPECT_NEAR(fast, plain, 1e-9 * std::fabs(plain) + 1e-13) << c << " " << band;
      }
    }
  }
  RecordProperty("fast_band_max_rel_error", std::to_string(worst));
}

TEST(BeamCsqmi, EmptyBeamIsZero) {
  CsqmiScratch s;
  EXPECT_EQ(beam_csqmi({}, {}, 5.0, 0.1, 6.0, s), 0.0);
}

TEST(BeamCsqmi, BandErrorIsBoundedOnTheSameBeams) {
  // Documented bound: with a band of b sigmas the dropped kernel values are below
  // exp(-b^2/4) of K(0). On these beams 6 sigma stays within 2e-3 bits and 8
  // sigma within 1e-5 bits (relative 1e-5 / 1e-7 order); 4 sigma is visibly worse.
  std::mt19937_64 rng(7);
  const double sigma = 0.1;
  CsqmiScratch s;
  double worst6 = 0, worst8 = 0, worst6_rel = 0;
  for (size_t c = 1; c <= 12; ++c) {
    for (int r = 0; r < 6; ++r) {
      const RandomBeam b = random_beam(rng, c, sigma);
      const double exact = beam_csqmi(b.o, b.mu, b.max_range, sigma, INFINITY, s);
      const double b6 = beam_csqmi(b.o, b.mu, b.max_range, sigma, 6.0, s);
      const double b8 = beam_csqmi(b.o, b.mu, b.max_range, sigma, 8.0, s);
      worst6 = std::max(worst6, std::fabs(b6 - exact));
      worst6_rel = std::max(worst6_rel, std::fabs(b6 - exact) / exact);
      worst8 = std::max(worst8, std::fabs(b8 - exact));
      // A band too wide to drop anything checks the inlined exponential.
      EXPECT_NEAR(beam_csqmi(b.o, b.mu, b.max_range, sigma, 50.0, s), exact, 1e-12 * exact);
    }
  }
  RecordProperty("band6_max_abs_error_bits", std::to_string(worst6));
  RecordProperty("band6_max_rel_error", std::to_string(worst6_rel));
  RecordProperty("band8_max_abs_error_bits", std::to_string(worst8));
  std::printf("band 6 sigma: max |error| %.3g bits (relative %.3g); band 8 sigma: %.3g bits\n", worst6,
              worst6_rel, worst8);
  EXPECT_LT(worst6, 2e-3);
  EXPECT_LT(worst8, 1e-5);
  EXPECT_LT(worst8, worst6 + 1e-15);
}

TEST(BeamCsqmi, KnownCellsScoreFarBelowUnknownCells) {
  CsqmiScratch s;
  std::vector<double> mu, unknown, known_free;
  for (int i = 0; i < 15; ++i) {
    mu.push_back(0.3 * (i + 0.5));
    unknown.push_back(0.5);
    // Fully known: o = 0.001. (OctoMap's clamp 0.12 is not "fully known" for
    // the plain formula: see PlainFormulaKeepsClampedFreeCellsInformation.)
    known_free.push_back(0.001);
  }
  const double u = beam_csqmi(unknown, mu, 5.0, 0.1, 6.0, s);
  const double k = beam_csqmi(known_free, mu, 5.0, 0.1, 6.0, s);
  EXPECT_GT(u, 0.5);
  EXPECT_LT(k, 0.5 * u);
  EXPECT_GE(k, 0.0);
}

TEST(BeamCsqmi, PlainFormulaKeepsClampedFreeCellsInformation) {
  // The beam formula itself: 30 cells at o = 0.12 (OctoMap's lower clamp) score
  // far more than 30 unknown cells at 0.1 m spacing (5.4 vs 0.59 bits), because
  // each keeps H(0.12) = 0.53 bits. This is why the objectives treat clamped
  // cells as certain (o = 0) by default; see clamp_test.cc and params.h.
  CsqmiScratch s;
  std::vector<double> mu, unknown(30, 0.5), clamped(30, 0.12);
  for (int i = 0; i < 30; ++i) mu.push_back(0.1 * (i + 1));
  const double u = beam_csqmi(unknown, mu, 3.05, 0.1, 6.0, s);
  const double c = beam_csqmi(clamped, mu, 3.05, 0.1, 6.0, s);
  // The values from the formula written plainly (0.591 and 5.41 bits), not
  // remembered; "far more" is the claim.
  EXPECT_NEAR(u, plain_banded_csqmi(unknown, mu, 3.05, 0.1, 6.0), 1e-9 * u);
  EXPECT_NEAR(c, plain_banded_csqmi(clamped, mu, 3.05, 0.1, 6.0), 1e-9 * c);
  EXPECT_GT(c, 9.0 * u);
  // Certain-free cells (o = 0, what the objectives make of clamped ones) carry nothing.
  EXPECT_EQ(beam_csqmi(std::vector<double>(30, 0.0), mu, 3.05, 0.1, 6.0, s), 0.0);
}

TEST(FastExp, BandKernelIsExactToRounding) {
  // The 64-per-unit table with a degree-5 factor: truncation below 4e-16, so
  // the error is rounding (a few ulp) over the whole table range.
  double worst = 0;
  for (double x = 0; x <= detail::ExpTable::kMax; x += 0.000317) {
    worst = std::max(worst, std::fabs(detail::exp_neg_band(x) / std::exp(-x) - 1));
  }
  RecordProperty("band_kernel_max_rel_error", std::to_string(worst));
  EXPECT_LT(worst, 2e-15);
}

TEST(BeamCsqmi, BandPassesMatchThePlainFormulaOnClusteredBeams) {
  // The pair passes shrink their j range from both ends; beams of dense runs
  // (spacing 0.05 to 0.5 sigma) between sparse stretches and gaps wider than the
  // band exercise ranges that end inside, before and after a run.
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  CsqmiScratch s;
  double worst = 0;
  for (int r = 0; r < 200; ++r) {
    std::vector<double> o, mu;
    double m = 0.0;
    const size_t c = 1 + size_t(80 * u(rng));
    for (size_t i = 0; i < c; ++i) {
      const double kind = u(rng);
      const bool dense = (i / 7) % 3 == size_t(r) % 3;
      m += 0.1 * (dense ? 0.05 + 0.45 * u(rng) : kind < 0.2 ? 7.0 : 0.5 + 3.0 * u(rng));
      o.push_back(kind < 0.4 ? 0.5 : 0.02 + 0.9 * u(rng));
      mu.push_back(m);
    }
    const double max_range = m + 0.1 * 3.0 * u(rng);
    for (double band : {3.0, 6.0}) {
      const double plain = plain_banded_csqmi(o, mu, max_range, 0.1, band);
      const double fast = beam_csqmi(o, mu, max_range, 0.1, band, s);
      worst = std::max(worst, std::fabs(fast - plain) / std::fabs(plain));
      EXPECT_NEAR(fast, plain, 1e-11 * std::fabs(plain) + 1e-14) << r << " " << band;
    }
  }
  RecordProperty("clustered_max_rel_error", std::to_string(worst));
}

TEST(BeamCsqmi, Avx2AndSse2BandLoopsGiveTheSameBits) {
  // The band pair loop runs as AVX2 where the CPU has it and as SSE2
  // elsewhere; a study must not depend on which. Same lanes, same operations,
  // same order of sums: the values are equal bit for bit, on sparse and on
  // clustered beams of every length up to 80 cells.
  const bool default_avx2 = simd::set_avx2(true);
  if (!simd::use_avx2()) GTEST_SKIP() << "no AVX2 build to compare (CPU or build without it)";
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  CsqmiScratch s;
  int compared = 0;
  for (int r = 0; r < 400; ++r) {
    std::vector<double> o, mu;
    double m = 0.0;
    const size_t c = 1 + size_t(r % 80);
    const double spacing = r % 2 ? 0.3 : 0.02 + 0.3 * u(rng);
    for (size_t i = 0; i < c; ++i) {
      m += spacing * (0.05 + 1.5 * u(rng));
      o.push_back(u(rng) < 0.5 ? 0.5 : 0.02 + 0.96 * u(rng));
      mu.push_back(m);
    }
    const double max_range = m + 0.3 * u(rng);
    for (double band : {3.0, 6.0}) {
      simd::set_avx2(true);
      const double avx2 = beam_csqmi(o, mu, max_range, 0.1, band, s);
      simd::set_avx2(false);
      const double sse2 = beam_csqmi(o, mu, max_range, 0.1, band, s);
      EXPECT_EQ(std::bit_cast<uint64_t>(avx2), std::bit_cast<uint64_t>(sse2)) << r << " " << band;
      ++compared;
    }
  }
  simd::set_avx2(default_avx2);
  EXPECT_EQ(compared, 800);
}

}  // namespace
}  // namespace coexplore
