// The per-trial metrics on scripted inputs with hand-computed values.
#include "coexplore/experiments/trial_metrics.h"

#include <gtest/gtest.h>

namespace coexplore {
namespace {

TEST(RoiDwell, CountsFromTheSecondOfEntry) {
  RoiDwell d;
  // t = 0 outside, enters at t = 2, leaves at t = 4, back at t = 6 for one second.
  const bool inside[] = {false, false, true, true, false, false, true, false};
  for (int t = 0; t < 8; ++t) d.add_second(inside[t], t == 0);
  // Seconds after entry: t = 2..7 -> 6 counted, inside at t = 2, 3, 6 -> 3.
  EXPECT_DOUBLE_EQ(d.fraction(), 3.0 / 6.0);
}

TEST(RoiDwell, StartInsideDoesNotCountTheFirstRow) {
  RoiDwell d;
  d.add_second(true, true);
  EXPECT_EQ(d.fraction(), 0.0);  // nothing counted yet
  d.add_second(true, false);
  d.add_second(false, false);
  EXPECT_DOUBLE_EQ(d.fraction(), 0.5);
  RoiDwell never;
  for (int t = 0; t < 5; ++t) never.add_second(false, t == 0);
  EXPECT_EQ(never.fraction(), 0.0);
}

TEST(RoiHalfTime, FirstSecondAtOrBelowHalf) {
  RoiHalfTime h(100.0);
  h.add_second(0, 100);
  h.add_second(1, 60);
  EXPECT_EQ(h.seconds(), -1.0);
  h.add_second(2, 50);  // exactly half counts
  h.add_second(3, 10);
  EXPECT_EQ(h.seconds(), 2.0);
}

TEST(TimeToReductionFraction, FirstTimeAtOrBeyondTheFractionOfTheFinalReduction) {
  const std::vector<double> t = {0, 1, 2, 3, 4};
  // Removes 10 bits by the end: 90% is 9 bits, first reached at t = 3.
  EXPECT_EQ(time_to_reduction_fraction(t, {100, 95, 92, 91, 90}, 0.9), 3.0);
  EXPECT_EQ(time_to_reduction_fraction(t, {100, 95, 92, 91, 90}, 0.5), 1.0);
  EXPECT_EQ(time_to_reduction_fraction(t, {100, 95, 92, 91, 90}, 1.0), 4.0);
  // A rise and fall: the first crossing counts, not the last.
  EXPECT_EQ(time_to_reduction_fraction(t, {100, 80, 95, 91, 90}, 0.9), 1.0);
  // Nothing removed, or entropy that grew: no time.
  EXPECT_EQ(time_to_reduction_fraction(t, {100, 100, 100, 100, 100}, 0.9), -1.0);
  EXPECT_EQ(time_to_reduction_fraction(t, {100, 101, 102, 103, 104}, 0.9), -1.0);
  EXPECT_EQ(time_to_reduction_fraction({}, {}, 0.9), -1.0);
  EXPECT_THROW(time_to_reduction_fraction(t, {1, 2}, 0.9), std::invalid_argument);
  EXPECT_THROW(time_to_reduction_fraction(t, {100, 95, 92, 91, 90}, 0.0), std::invalid_argument);
  EXPECT_THROW(time_to_reduction_fraction(t, {100, 95, 92, 91, 90}, 1.5), std::invalid_argument);
}

TEST(EarlyOccludedDistance, MeanOverTheFirstObservedOccludedCells) {
  // A 10 x 1 x 1 row of 1 m cells; the human at x = 0. ROI cells 2..9, the
  // human saw 2 and 3, so 4..9 are occluded.
  const GridGeometry g({0, 0, 0}, {10, 1, 1}, 1.0);
  OccupancyGrid m(g);
  for (int i = 2; i < 10; ++i) m.set_roi(i, true);
  m.set_log_odds(2, -0.4f);
  m.set_log_odds(3, -0.4f);
  EarlyOccludedDistance e(m, {0.0, 0.5, 0.5}, /*count=*/2);
  EXPECT_EQ(e.occluded_cells(), 6);
  EXPECT_EQ(e.metres(), -1.0);
  m.set_log_odds(7, -0.4f);  // centre x = 7.5
  e.add_second(m);
  EXPECT_DOUBLE_EQ(e.metres(), 7.5);
  m.set_log_odds(5, -0.4f);  // 5.5
  m.set_log_odds(9, -0.4f);  // 9.5, observed in the same second but after 5 in index order: the third, not counted
  e.add_second(m);
  EXPECT_DOUBLE_EQ(e.metres(), (7.5 + 5.5) / 2);
}

}  // namespace
}  // namespace coexplore
