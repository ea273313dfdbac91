// OAVI on hand-computed rays (paper section III-C, METHOD.md §6).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "coexplore/map/entropy.h"
#include "coexplore/objective/beam.h"

namespace coexplore {
namespace {

constexpr double kAlphaRoi = 0.10, kAlphaPa = 0.15, kDmax = 5.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

OaviCell unknown(bool roi = true, double d = kInf) { return {0.5, 1.0, roi, false, d}; }
OaviCell known(double o, bool roi = false, double d = kInf) { return {o, binary_entropy(o), roi, true, d}; }

TEST(Oavi, AllUnknownRay) {
  // P_V = 1, 1/2, 1/4, 1/8; H = 1; I_ROI = 1; I_PA = alpha_PA (d infinite).
  const std::vector<OaviCell> ray{unknown(), unknown(), unknown(), unknown()};
  const OaviTerms t = beam_oavi(ray, kAlphaRoi, kAlphaPa, kDmax);
  EXPECT_DOUBLE_EQ(t.uncertainty, 1.875);
  EXPECT_DOUBLE_EQ(t.roi, 4.0);
  EXPECT_DOUBLE_EQ(t.proximity, 4 * kAlphaPa);
  EXPECT_DOUBLE_EQ(t.oavi, 1.875 * kAlphaPa);
}

TEST(Oavi, KnownFreeRayOutsideRoi) {
  const double o = 0.12, h = binary_entropy(o);
  const std::vector<OaviCell> ray{known(o), known(o), known(o)};
  const OaviTerms t = beam_oavi(ray, kAlphaRoi, kAlphaPa, kDmax);
  const double ua = h * (1 + 0.88 + 0.88 * 0.88);
  EXPECT_NEAR(t.uncertainty, ua, 1e-15);
  EXPECT_NEAR(t.roi, 3 * kAlphaRoi, 1e-15);
  EXPECT_NEAR(t.proximity, 3 * kAlphaPa, 1e-15);
  EXPECT_NEAR(t.oavi, ua * kAlphaRoi * kAlphaPa, 1e-15);
}

TEST(Oavi, OccupiedCellBlocksWhatLiesBehind) {
  // unknown, occupied (0.97), unknown, unknown: P_V = 1, 0.5, 0.015, 0.0075.
  const double ho = binary_entropy(0.97);
  const std::vector<OaviCell> ray{unknown(), known(0.97, true), unknown(), unknown()};
  const OaviTerms t = beam_oavi(ray, kAlphaRoi, kAlphaPa, kDmax);
  const double ua = 1.0 + 0.5 * ho + 0.015 + 0.0075;
  EXPECT_NEAR(t.uncertainty, ua, 1e-15);
  EXPECT_NEAR(t.oavi, ua * kAlphaPa, 1e-15);
  // The two cells behind the occupied one add (0.015 + 0.0075) * alpha_PA only.
  const std::vector<OaviCell> front{unknown(), known(0.97, true)};
  EXPECT_NEAR(t.oavi - beam_oavi(front, kAlphaRoi, kAlphaPa, kDmax).oavi, 0.0225 * kAlphaPa, 1e-15);
}

TEST(Oavi, UnknownCellsNearAndFarFromAnObservedSurface) {
  // Unknown cell at d = 0.5 m: I_PA = 4.5; at d = 4 m: 1; beyond d_max: alpha_PA;
  // an observed cell near the surface: alpha_PA. All outside the ROI.
  const std::vector<OaviCell> near{unknown(false, 0.5)}, far{unknown(false, 4.0)},
      beyond{unknown(false, 6.0)}, seen{known(0.12, false, 0.5)};
  EXPECT_DOUBLE_EQ(beam_oavi(near, kAlphaRoi, kAlphaPa, kDmax).oavi, 1.0 * kAlphaRoi * 4.5);
  EXPECT_DOUBLE_EQ(beam_oavi(far, kAlphaRoi, kAlphaPa, kDmax).oavi, 1.0 * kAlphaRoi * 1.0);
  EXPECT_DOUBLE_EQ(beam_oavi(beyond, kAlphaRoi, kAlphaPa, kDmax).oavi, kAlphaRoi * kAlphaPa);
  EXPECT_DOUBLE_EQ(beam_oavi(seen, kAlphaRoi, kAlphaPa, kDmax).proximity, kAlphaPa);
  // d = d_max exactly is still "within": weight 0, below alpha_PA.
  const std::vector<OaviCell> edge{unknown(false, kDmax)};
  EXPECT_DOUBLE_EQ(beam_oavi(edge, kAlphaRoi, kAlphaPa, kDmax).proximity, 0.0);
  // Two unknown cells, near then far: the second is seen with P_V = 1/2.
  const std::vector<OaviCell> both{unknown(true, 1.0), unknown(true, 3.0)};
  EXPECT_DOUBLE_EQ(beam_oavi(both, kAlphaRoi, kAlphaPa, kDmax).oavi, 4.0 + 0.5 * 2.0);
}

TEST(Oavi, TermsBehindAKnownOccupiedCellScaleByOneMinusO) {
  const std::vector<OaviCell> rest{unknown(true, 1.0), known(0.3), unknown(false), unknown(true, 2.5)};
  for (double o : {0.55, 0.7, 0.97}) {
    std::vector<OaviCell> ray{known(o, true, 0.0)};
    ray.insert(ray.end(), rest.begin(), rest.end());
    const OaviTerms with = beam_oavi(ray, kAlphaRoi, kAlphaPa, kDmax);
    const OaviTerms first = beam_oavi(std::span(ray).first(1), kAlphaRoi, kAlphaPa, kDmax);
    const OaviTerms alone = beam_oavi(rest, kAlphaRoi, kAlphaPa, kDmax);
    EXPECT_NEAR(with.oavi - first.oavi, (1 - o) * alone.oavi, 1e-14);
    EXPECT_NEAR(with.uncertainty - first.uncertainty, (1 - o) * alone.uncertainty, 1e-14);
    // I_ROI and I_PA are per-cell weights: visibility does not scale them.
    EXPECT_NEAR(with.roi - first.roi, alone.roi, 1e-14);
  }
}

TEST(Oavi, EmptyRayIsZero) {
  const OaviTerms t = beam_oavi({}, kAlphaRoi, kAlphaPa, kDmax);
  EXPECT_EQ(t.oavi, 0.0);
  EXPECT_EQ(t.uncertainty, 0.0);
}

}  // namespace
}  // namespace coexplore
