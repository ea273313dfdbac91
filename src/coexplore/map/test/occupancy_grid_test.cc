// Entropy, clamping, counts and argument checks of the grid itself.
#include "coexplore/map/occupancy_grid.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "coexplore/map/occupancy_model.h"

namespace coexplore {
namespace {

TEST(Entropy, KnownValues) {
  EXPECT_DOUBLE_EQ(binary_entropy(0.5), 1.0);
  EXPECT_DOUBLE_EQ(binary_entropy_log_odds(0.0), 1.0);
  EXPECT_EQ(binary_entropy(0.0), 0.0);
  EXPECT_EQ(binary_entropy(1.0), 0.0);
  // H(0.25) = 2 - 0.75 log2 3.
  EXPECT_NEAR(binary_entropy(0.25), 2.0 - 0.75 * std::log2(3.0), 1e-15);
  EXPECT_NEAR(binary_entropy(0.7), binary_entropy(0.3), 1e-15);
  // The log-odds form equals the probability form, and stays finite far out.
  for (double l = -30.0; l <= 30.0; l += 0.37) {
    EXPECT_NEAR(binary_entropy_log_odds(l), binary_entropy(probability_from_log_odds(l)), 1e-12) << l;
  }
  EXPECT_GT(binary_entropy_log_odds(200.0), 0.0);
  EXPECT_LT(binary_entropy_log_odds(200.0), 1e-80);
  EXPECT_NEAR(log_odds_from_probability(probability_from_log_odds(1.3)), 1.3, 1e-12);
}

TEST(OccupancyGrid, FreshGridIsUnknownWithOneBitPerCell) {
  OccupancyGrid grid(GridGeometry({0, 0, 0}, {1, 2, 3}, 0.5));
  EXPECT_EQ(grid.num_cells(), 2 * 4 * 6);
  EXPECT_DOUBLE_EQ(grid.map_entropy_bits(), 48.0);
  EXPECT_DOUBLE_EQ(grid.roi_entropy_bits(), 0.0);
  const MapCounts c = grid.counts();
  EXPECT_EQ(c.unknown, 48);
  EXPECT_EQ(c.free + c.occupied + c.roi, 0);
  EXPECT_TRUE(std::isinf(grid.distance(7)));
  EXPECT_EQ(grid.state(7), CellState::kUnknown);
}

TEST(OccupancyGrid, RunningEntropyMatchesRecompute) {
  OccupancyGrid grid(GridGeometry({-1, -1, 0}, {1, 1, 1}, 0.1));
  const OccupancyModel m;
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int64_t> cell(0, grid.num_cells() - 1);
  std::uniform_int_distribution<int> op(0, 9);
  for (int i = 0; i < 200000; ++i) {
    const int64_t c = cell(rng);
    const int o = op(rng);
    if (o < 4) {
      grid.add_log_odds(c, m.l_miss());
    } else if (o < 8) {
      grid.add_log_odds(c, m.l_hit());
    } else {
      grid.set_roi(c, o == 8);
    }
  }
  const auto [map, roi] = grid.recompute_entropy_bits();
  EXPECT_NEAR(grid.map_entropy_bits(), map, 1e-6 * map);
  EXPECT_NEAR(grid.roi_entropy_bits(), roi, 1e-6 * std::max(roi, 1.0));
  EXPECT_LT(map, grid.num_cells());  // observations removed uncertainty
  EXPECT_GT(roi, 0.0);
}

TEST(OccupancyGrid, ClampsAtBounds) {
  OccupancyGrid grid(GridGeometry({0, 0, 0}, {1, 1, 1}, 0.5));
  const OccupancyModel m;
  for (int i = 0; i < 50; ++i) grid.add_log_odds(0, m.l_hit());
  for (int i = 0; i < 50; ++i) grid.add_log_odds(1, m.l_miss());
  EXPECT_FLOAT_EQ(grid.log_odds(0), m.l_max());
  EXPECT_FLOAT_EQ(grid.log_odds(1), m.l_min());
  EXPECT_NEAR(grid.probability(0), 0.971, 1e-6);
  EXPECT_NEAR(grid.probability(1), 0.1192, 1e-6);
  // One miss takes a clamped occupied cell below the bound; it stays occupied.
  grid.add_log_odds(0, m.l_miss());
  EXPECT_FLOAT_EQ(grid.log_odds(0), m.l_max() + m.l_miss());
  EXPECT_EQ(grid.state(0), CellState::kOccupied);
  EXPECT_EQ(grid.state(1), CellState::kFree);
}

TEST(OccupancyGrid, CountsByState) {
  OccupancyGrid grid(GridGeometry({0, 0, 0}, {2, 1, 1}, 0.5));  // 4 x 2 x 2 = 16 cells
  grid.set_log_odds(0, 0.0f);   // observed, log-odds 0: occupied (OctoMap threshold 0.5 inclusive)
  grid.set_log_odds(1, -0.4f);  // free
  grid.set_log_odds(2, 0.8f);   // occupied
  grid.set_roi(2, true);
  grid.set_roi(5, true);        // unknown ROI cell
  const MapCounts c = grid.counts();
  EXPECT_EQ(c.unknown, 13);
  EXPECT_EQ(c.free, 1);
  EXPECT_EQ(c.occupied, 2);
  EXPECT_EQ(c.roi, 2);
  EXPECT_NEAR(grid.roi_entropy_bits(), 1.0 + binary_entropy_log_odds(0.8f), 1e-9);
  grid.set_roi(5, false);
  EXPECT_NEAR(grid.roi_entropy_bits(), binary_entropy_log_odds(0.8f), 1e-9);
  EXPECT_EQ(grid.counts().roi, 1);
}

// The running ROI centroid against the mean of the ROI cells' centres, while
// cells join and leave the ROI (twice-marked cells count once).
TEST(OccupancyGrid, RoiCentroidIsTheMeanOfRoiCellCentres) {
  for (bool planar : {false, true}) {
    const GridGeometry geo = planar ? GridGeometry::Planar({-1, 2}, {5, 7}, 0.25)
                                    : GridGeometry({-1, 2, 0}, {5, 7, 3}, 0.25);
    OccupancyGrid g(geo);
    EXPECT_FALSE(g.roi_centroid().has_value());
    std::mt19937_64 rng(3);
    std::uniform_int_distribution<int64_t> cell(0, g.num_cells() - 1);
    for (int round = 0; round < 50; ++round) {
      for (int k = 0; k < 40; ++k) g.set_roi(cell(rng), rng() % 3 != 0);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int64_t n = 0;
      for (int64_t i = 0; i < g.num_cells(); ++i)
        if (g.roi(i)) sum += geo.center(i), ++n;
      ASSERT_EQ(g.roi_centroid().has_value(), n > 0);
      if (n > 0) {
        EXPECT_LT((*g.roi_centroid() - sum / double(n)).norm(), 1e-9) << round;
      }
    }
    for (int64_t i = 0; i < g.num_cells(); ++i) g.set_roi(i, false);
    EXPECT_FALSE(g.roi_centroid().has_value());
  }
}

TEST(OccupancyGrid, DistanceOnlyDecreases) {
  OccupancyGrid grid(GridGeometry({0, 0, 0}, {1, 1, 1}, 0.5));
  grid.lower_distance(3, 2.0f);
  grid.lower_distance(3, 3.0f);
  EXPECT_EQ(grid.distance(3), 2.0f);
  grid.lower_distance(3, 0.5f);
  EXPECT_EQ(grid.distance(3), 0.5f);
}

TEST(GridGeometry, ConversionsRoundTrip) {
  const GridGeometry g({-1.5, 0.25, 2.0}, {1.5, 1.0, 2.9}, 0.3);
  EXPECT_EQ(g.dims(), CellIndex(10, 3, 3));  // 0.75 / 0.3 and 0.9 / 0.3 round up
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    const CellIndex c = g.cell(i);
    EXPECT_EQ(g.linear(c), i);
    EXPECT_EQ(g.cell_of(g.center(c)), c);
    EXPECT_TRUE(g.contains(g.center(c)));
  }
  EXPECT_FALSE(g.contains(Eigen::Vector3d(g.max().x(), 0.5, 2.1)));  // half-open
  EXPECT_TRUE(g.contains(g.min()));
  EXPECT_FALSE(g.contains(Eigen::Vector3d(NAN, 0.5, 2.1)));
  const GridGeometry p = GridGeometry::Planar({0, 0}, {3, 2}, 0.25);
  EXPECT_TRUE(p.is_planar());
  EXPECT_EQ(p.dims(), CellIndex(12, 8, 1));
  EXPECT_EQ(p.cell_of({0.25, 0.5, 0.1}), CellIndex(1, 2, 0));  // a face belongs to the upper cell
  EXPECT_FALSE(p.contains(Eigen::Vector3d(1.0, 1.0, 0.25)));    // above the single layer
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

TEST(GridGeometry, BadArgumentsThrowNamingTheValue) {
  EXPECT_NE(error_of([] { GridGeometry({0, 0, 0}, {1, 1, 1}, 0.0); }).find("got 0"), std::string::npos);
  EXPECT_NE(error_of([] { GridGeometry({0, 0, 0}, {1, 1, 1}, -0.5); }).find("-0.5"), std::string::npos);
  EXPECT_NE(error_of([] { GridGeometry({0, 0, 0}, {1, 1, 1}, NAN); }).find("nan"), std::string::npos);
  const std::string inv = error_of([] { GridGeometry({0, 2.5, 0}, {1, 1.5, 1}, 0.1); });
  EXPECT_NE(inv.find("2.5"), std::string::npos) << inv;
  EXPECT_NE(inv.find("1.5"), std::string::npos) << inv;
  EXPECT_NE(error_of([] { GridGeometry({0, 0, 1}, {1, 1, 1}, 0.1); }).find("min 1 >= max 1"),
            std::string::npos);
  EXPECT_NE(error_of([] { GridGeometry::Planar({0, 0}, {-1, 1}, 0.1); }).find("-1"), std::string::npos);
}

TEST(OccupancyModel, DefaultsAndValidation) {
  const OccupancyModel m;
  EXPECT_NO_THROW(m.validate());
  EXPECT_NEAR(m.l_hit(), std::log(0.7 / 0.3), 1e-6);
  EXPECT_NEAR(m.l_miss(), std::log(0.4 / 0.6), 1e-6);
  OccupancyModel bad = m;
  bad.p_hit = 0.4;
  EXPECT_NE(error_of([&] { bad.validate(); }).find("0.4"), std::string::npos);
  bad = m;
  bad.p_miss = 0.6;
  EXPECT_NE(error_of([&] { bad.validate(); }).find("0.6"), std::string::npos);
  bad = m;
  bad.p_max = 1.0;
  EXPECT_NE(error_of([&] { bad.validate(); }).find("p_max"), std::string::npos);
  bad = m;
  bad.p_min = 0.6;
  EXPECT_NE(error_of([&] { bad.validate(); }).find("0.6"), std::string::npos);
}

}  // namespace
}  // namespace coexplore
