// The per-scan rules, no-return handling and the distance update of eq. 1.
#include "coexplore/map/scan_integrator.h"
#include "coexplore/base/simd.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "coexplore/map/test/reference_integrator.h"
#include "coexplore/map/test/synthetic_scene.h"

namespace coexplore {
namespace {

using Points = std::vector<Eigen::Vector3f>;

// A 10 x 3 x 3 grid of 0.5 m cells over [0,5] x [0,1.5] x [0,1.5]; the sensor
// sits in cell (0,1,1) and rays run along the middle row.
struct Row : ::testing::Test {
  GridGeometry g{{0, 0, 0}, {5, 1.5, 1.5}, 0.5};
  OccupancyGrid grid{g};
  ScanIntegrator integ{g};
  ScanOptions opt;
  Eigen::Vector3d origin{0.25, 0.75, 0.75};
  float lo(int x, int y = 1, int z = 1) const { return grid.log_odds(g.linear({x, y, z})); }
  float dist(int x, int y = 1, int z = 1) const { return grid.distance(g.linear({x, y, z})); }
  CellState st(int x, int y = 1, int z = 1) const { return grid.state(g.linear({x, y, z})); }
  Row() { opt.update_distance = false; }
};

TEST_F(Row, OneRayMissesThenHits) {
  const Points pts{{3.1f, 0.75f, 0.75f}};  // ends in cell 6
  const ScanReport r = integ.integrate(grid, origin, pts, opt);
  for (int x = 0; x < 6; ++x) EXPECT_FLOAT_EQ(lo(x), opt.model.l_miss()) << x;
  EXPECT_FLOAT_EQ(lo(6), opt.model.l_hit());
  for (int x = 7; x < 10; ++x) EXPECT_EQ(st(x), CellState::kUnknown) << x;
  EXPECT_EQ(r.rays, 1);
  EXPECT_EQ(r.hits, 1);
  EXPECT_EQ(r.cells_hit, 1);
  EXPECT_EQ(r.cells_missed, 6);
  const MapCounts c = grid.counts();
  EXPECT_EQ(c.free, 6);
  EXPECT_EQ(c.occupied, 1);
  EXPECT_EQ(c.unknown, g.num_cells() - 7);
  const auto [map, roi] = grid.recompute_entropy_bits();
  EXPECT_NEAR(grid.map_entropy_bits(), map, 1e-9);
  EXPECT_EQ(roi, 0.0);
}

TEST_F(Row, ManyRaysThroughACellMissItOnce) {
  Points pts;
  for (int i = 0; i < 50; ++i) pts.emplace_back(4.6f, 0.6f + 0.005f * i, 0.75f);  // all end in cell 9
  const ScanReport r = integ.integrate(grid, origin, pts, opt);
  for (int x = 0; x < 9; ++x) EXPECT_FLOAT_EQ(lo(x), opt.model.l_miss()) << x;
  EXPECT_FLOAT_EQ(lo(9), opt.model.l_hit());
  EXPECT_EQ(r.cells_hit, 1);
  EXPECT_EQ(r.hits, 50);
  // A second scan is a new scan: one more miss each.
  integ.integrate(grid, origin, pts, opt);
  EXPECT_FLOAT_EQ(lo(3), 2 * opt.model.l_miss());
}

TEST_F(Row, HitBeatsMissWithinAScan) {
  // Ray A ends in cell 4; ray B passes through cell 4 to cell 8. Either order.
  for (const Points& pts : {Points{{2.2f, 0.75f, 0.75f}, {4.2f, 0.75f, 0.75f}},
                            Points{{4.2f, 0.75f, 0.75f}, {2.2f, 0.75f, 0.75f}}}) {
    OccupancyGrid fresh(g);
    integ.integrate(fresh, origin, pts, opt);
    EXPECT_FLOAT_EQ(fresh.log_odds(g.linear({4, 1, 1})), opt.model.l_hit());
    EXPECT_FLOAT_EQ(fresh.log_odds(g.linear({8, 1, 1})), opt.model.l_hit());
    EXPECT_FLOAT_EQ(fresh.log_odds(g.linear({6, 1, 1})), opt.model.l_miss());
  }
}

TEST_F(Row, RepeatedScansClamp) {
  const Points pts{{3.1f, 0.75f, 0.75f}};
  for (int i = 0; i < 40; ++i) integ.integrate(grid, origin, pts, opt);
  EXPECT_FLOAT_EQ(lo(2), opt.model.l_min());
  EXPECT_FLOAT_EQ(lo(6), opt.model.l_max());
  OccupancyModel m;
  m.p_min = 0.3;
  m.p_max = 0.8;
  opt.model = m;
  // The map owns its clamping range: a sensor with other bounds is refused.
  EXPECT_THROW(integ.integrate(grid, origin, pts, opt), std::invalid_argument);
  OccupancyGrid other(g, m);
  for (int i = 0; i < 10; ++i) integ.integrate(other, origin, pts, opt);
  EXPECT_NEAR(other.probability(g.linear({2, 1, 1})), 0.3, 1e-6);
  EXPECT_NEAR(other.probability(g.linear({6, 1, 1})), 0.8, 1e-6);
}

TEST_F(Row, NoReturnClearsToMaxRangeAndMarksNothing) {
  opt.max_range = 2.0;  // the truncated end is x = 2.25, in cell 4
  const Points pts{{9.0f, 0.75f, 0.75f}};
  const ScanReport r = integ.integrate(grid, origin, pts, opt);
  for (int x = 0; x < 4; ++x) EXPECT_EQ(st(x), CellState::kFree) << x;
  EXPECT_EQ(st(4), CellState::kUnknown);  // the truncated end cell is left alone
  EXPECT_EQ(st(5), CellState::kUnknown);
  EXPECT_EQ(grid.counts().occupied, 0);
  EXPECT_EQ(r.no_return, 1);
  EXPECT_EQ(r.hits, 0);
  EXPECT_EQ(r.cells_missed, 4);
  // Exactly at max range is still a return (OctoMap: norm <= maxrange).
  OccupancyGrid other(g);
  integ.integrate(other, origin, Points{{2.25f, 0.75f, 0.75f}}, opt);
  EXPECT_EQ(other.state(g.linear({4, 1, 1})), CellState::kOccupied);
}

TEST_F(Row, ReturnOutsideTheMapClearsToTheBorder) {
  opt.max_range = 20.0;
  const ScanReport r = integ.integrate(grid, origin, Points{{7.0f, 0.75f, 0.75f}}, opt);
  for (int x = 0; x < 10; ++x) EXPECT_EQ(st(x), CellState::kFree) << x;
  EXPECT_EQ(r.hits, 0);
  EXPECT_EQ(r.cells_missed, 10);
}

TEST_F(Row, NonFinitePointsAreSkippedAndCounted) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const Points pts{{nan, 0.75f, 0.75f}, {3.1f, 0.75f, 0.75f}, {inf, 0.75f, 0.75f}, {1.0f, -inf, 0.0f}};
  const ScanReport r = integ.integrate(grid, origin, pts, opt);
  EXPECT_EQ(r.skipped_nonfinite, 3);
  EXPECT_EQ(r.rays, 1);
  EXPECT_EQ(grid.counts().free, 6);
  EXPECT_EQ(grid.counts().occupied, 1);
}

TEST_F(Row, EmptyScanChangesNothing) {
  const ScanReport r = integ.integrate(grid, origin, Points{}, opt);
  EXPECT_EQ(r.rays, 0);
  EXPECT_EQ(grid.counts().unknown, g.num_cells());
}

TEST_F(Row, DistanceBehindAndBeforeTheHit) {
  opt.update_distance = true;
  opt.distance_max = 1.0;  // the hit point 2.35 extends to 3.35: cells 4..6
  integ.integrate(grid, origin, Points{{2.35f, 0.75f, 0.75f}}, opt);
  EXPECT_FLOAT_EQ(dist(4), 0.0f);
  EXPECT_FLOAT_EQ(dist(5), 0.5f);
  EXPECT_FLOAT_EQ(dist(6), 1.0f);
  EXPECT_TRUE(std::isinf(dist(7)));  // d_max limits the extension
  EXPECT_FLOAT_EQ(dist(0), 2.0f);
  EXPECT_FLOAT_EQ(dist(3), 0.5f);
  EXPECT_TRUE(std::isinf(dist(5, 0, 1)));  // off the ray
  // Behind the hit nothing is marked free or occupied.
  EXPECT_EQ(st(5), CellState::kUnknown);
}

TEST_F(Row, DistanceKeepsTheSmallerOfTwoRays) {
  opt.update_distance = true;
  opt.distance_max = 5.0;
  // Ray 1 hits cell 4, ray 2 hits cell 9 in a later scan (so the hit in cell 4 is not overwritten
  // by a miss within the scan). Cell 6 is 1.0 m behind hit 1 and 1.5 m before hit 2.
  for (int order = 0; order < 2; ++order) {
    OccupancyGrid fresh(g);
    const Points a{{2.35f, 0.75f, 0.75f}}, b{{4.6f, 0.75f, 0.75f}};
    integ.integrate(fresh, origin, order ? b : a, opt);
    integ.integrate(fresh, origin, order ? a : b, opt);
    EXPECT_FLOAT_EQ(fresh.distance(g.linear({6, 1, 1})), 1.0f);
    EXPECT_FLOAT_EQ(fresh.distance(g.linear({8, 1, 1})), 0.5f);
    EXPECT_FLOAT_EQ(fresh.distance(g.linear({4, 1, 1})), 0.0f);
  }
}

TEST(ScanIntegrator, DiagonalDistanceIsCentreToCentre) {
  const GridGeometry g({0, 0, 0}, {4, 4, 1}, 1.0);
  OccupancyGrid grid(g);
  ScanIntegrator integ(g);
  ScanOptions opt;
  opt.distance_max = 10.0;
  // From the centre of (0,0,0) to the centre of (1,1,0) and beyond: the exact
  // diagonal crosses corners; every visited cell gets its centre distance.
  integ.integrate(grid, {0.5, 0.5, 0.5}, std::vector<Eigen::Vector3f>{{1.5f, 1.6f, 0.5f}}, opt);
  EXPECT_FLOAT_EQ(grid.distance(g.linear({1, 1, 0})), 0.0f);
  EXPECT_FLOAT_EQ(grid.distance(g.linear({0, 0, 0})), std::sqrt(2.0f));
  EXPECT_FLOAT_EQ(grid.distance(g.linear({3, 3, 0})), std::sqrt(8.0f));
  EXPECT_FLOAT_EQ(grid.distance(g.linear({2, 3, 0})), std::sqrt(5.0f));
}

TEST(ScanIntegrator, PlanarGridInPlaneRays) {
  const GridGeometry g = GridGeometry::Planar({-2, -2}, {2, 2}, 0.25);
  OccupancyGrid grid(g);
  ScanIntegrator integ(g);
  ScanOptions opt;
  opt.max_range = 1.6;
  const Eigen::Vector3d o(0.1, 0.1, 0.125);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 360; ++i) {
    const double a = i * M_PI / 180.0, r = (i % 3 == 0) ? 5.0 : 1.5;  // every third ray: no return
    pts.emplace_back(float(o.x() + r * std::cos(a)), float(o.y() + r * std::sin(a)), 0.125f);
  }
  integ.integrate(grid, o, pts, opt);
  OccupancyGrid ref(g);
  testing::reference_integrate(ref, o, pts, opt);
  int occupied = 0;
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    ASSERT_EQ(grid.log_odds(i), ref.log_odds(i)) << i;
    ASSERT_EQ(grid.observed(i), ref.observed(i)) << i;
    ASSERT_EQ(grid.distance(i), ref.distance(i)) << i;
    if (grid.state(i) == CellState::kOccupied) {
      ++occupied;
      EXPECT_NEAR((g.center(i) - o).norm(), 1.5, 0.25 * std::sqrt(2.0));
    }
  }
  EXPECT_GT(occupied, 30);
  EXPECT_GT(grid.counts().free, 60);  // the disc of radius 1.5 holds ~113 cells
}

// The optimised integrator equals the naive reference (sets, OctoMap rules) on
// random scans of random scenes, log-odds, observed flag and distance alike.
TEST(ScanIntegrator, MatchesNaiveReferenceOnRandomScenes) {
  const GridGeometry g({-6, -6, -2}, {6, 6, 3}, 0.3);
  const DepthCamera cam = DepthCamera::D455(4.0, 8);
  OccupancyGrid grid(g), ref(g);
  ScanIntegrator integ(g);
  ScanOptions opt;
  opt.max_range = 4.0;
  opt.distance_max = 4.0;
  for (uint64_t s = 0; s < 6; ++s) {
    const Eigen::Vector3d pos(0.3 * s - 0.7, 0.2 * s - 0.4, 0.1 * s);
    const testing::Scene scene = testing::random_scene(100 + s, {0, 0, 0});
    const Eigen::Isometry3d pose = camera_pose_from_yaw(pos, 1.1 * s);
    auto pts = testing::render_points(cam, pose, scene, 200 + s);
    pts.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f);
    opt.update_distance = s != 3;
    integ.integrate(grid, pos, pts, opt);
    testing::reference_integrate(ref, pos, pts, opt);
  }
  int64_t observed = 0, with_distance = 0;
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    ASSERT_EQ(grid.log_odds(i), ref.log_odds(i)) << i;
    ASSERT_EQ(grid.observed(i), ref.observed(i)) << i;
    ASSERT_EQ(grid.distance(i), ref.distance(i)) << i;
    observed += grid.observed(i);
    with_distance += std::isfinite(grid.distance(i));
  }
  EXPECT_GT(observed, 2000);
  EXPECT_GT(with_distance, observed / 2);
  EXPECT_NEAR(grid.map_entropy_bits(), grid.recompute_entropy_bits().first, 1e-6 * g.num_cells());
}

// Eq. 1 extensions that leave the grid are cut just before the border and
// walked by the fast path: the same cells as the clipped reference walk. A
// camera close to the border, looking at it and along it, sends almost every
// extension out of the grid, through faces, edges and corners.
TEST(ScanIntegrator, ExtensionsLeavingTheGridMatchTheReference) {
  const GridGeometry g({-3, -3, -1}, {3, 3, 2}, 0.3);
  const DepthCamera cam = DepthCamera::D455(3.0, 8);
  OccupancyGrid grid(g), ref(g);
  ScanIntegrator integ(g);
  ScanOptions opt;
  opt.max_range = 3.0;
  opt.distance_max = 5.0;
  int64_t out_of_grid = 0, hits = 0;
  for (uint64_t s = 0; s < 8; ++s) {
    const Eigen::Vector3d pos(1.9 - 0.5 * (s % 3), -2.2 + 0.6 * (s % 4), 0.35 + 0.2 * (s % 2));
    const double yaw = -1.2 + 0.45 * s;
    const testing::Scene scene = testing::random_scene(300 + s, {0, 0, 0.5}, 8);
    const auto pts = testing::render_points(cam, camera_pose_from_yaw(pos, yaw), scene, 400 + s);
    for (const auto& p : pts) {
      const Eigen::Vector3d q = p.cast<double>();
      const double r = (q - pos).norm();
      if (r > opt.max_range || !g.contains(q)) continue;
      ++hits;
      out_of_grid += !g.contains(Eigen::Vector3d(q + (q - pos) * (opt.distance_max / r)));
    }
    integ.integrate(grid, pos, pts, opt);
    testing::reference_integrate(ref, pos, pts, opt);
  }
  EXPECT_GT(out_of_grid, 0.9 * hits);
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    ASSERT_EQ(grid.log_odds(i), ref.log_odds(i)) << i;
    ASSERT_EQ(grid.distance(i), ref.distance(i)) << i;
  }
}

// Walks run eight or four at a time on AVX-512 or AVX2 lanes where the CPU has them; the map must
// not depend on it. With and without the lanes every array is the same, and so
// are the entropy sums, whose value depends on the order of the updates.
TEST(ScanIntegrator, LaneWalksGiveTheSameMapAsOneRayAtATime) {
  const GridGeometry g({-6, -6, -2}, {6, 6, 3}, 0.3);
  const DepthCamera cam = DepthCamera::D455(4.0, 8);
  const bool default_avx2 = simd::set_avx2(true);
  if (!simd::use_avx2()) GTEST_SKIP() << "no AVX2 build to compare (CPU or build without it)";
  OccupancyGrid lanes(g), single(g);
  ScanIntegrator integ_lanes(g), integ_single(g);
  ScanOptions opt;
  opt.max_range = 4.0;
  opt.distance_max = 4.0;
  for (uint64_t s = 0; s < 6; ++s) {
    const Eigen::Vector3d pos(0.3 * s - 0.7, 0.2 * s - 0.4, 0.1 * s);
    const testing::Scene scene = testing::random_scene(500 + s, {0, 0, 0});
    const auto pts = testing::render_points(cam, camera_pose_from_yaw(pos, 0.9 * s), scene, 600 + s);
    opt.update_distance = s % 3 != 2;
    simd::set_avx2(true);
    const ScanReport a = integ_lanes.integrate(lanes, pos, pts, opt);
    simd::set_avx2(false);
    const ScanReport b = integ_single.integrate(single, pos, pts, opt);
    EXPECT_EQ(a.cells_missed, b.cells_missed);
    EXPECT_EQ(a.cells_hit, b.cells_hit);
  }
  simd::set_avx2(default_avx2);
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    ASSERT_EQ(lanes.log_odds(i), single.log_odds(i)) << i;
    ASSERT_EQ(lanes.observed(i), single.observed(i)) << i;
    ASSERT_EQ(lanes.distance(i), single.distance(i)) << i;
  }
  EXPECT_EQ(lanes.map_entropy_bits(), single.map_entropy_bits());
  EXPECT_GT(lanes.counts().free, 2000);
}

TEST(ScanIntegrator, BadArgumentsThrow) {
  const GridGeometry g({0, 0, 0}, {1, 1, 1}, 0.5);
  OccupancyGrid grid(g);
  ScanIntegrator integ(g);
  const std::vector<Eigen::Vector3f> pts{{0.5f, 0.5f, 0.5f}};
  ScanOptions opt;
  opt.max_range = -1.0;
  EXPECT_THROW(integ.integrate(grid, {0.1, 0.1, 0.1}, pts, opt), std::invalid_argument);
  opt = ScanOptions();
  opt.distance_max = 0.0;
  EXPECT_THROW(integ.integrate(grid, {0.1, 0.1, 0.1}, pts, opt), std::invalid_argument);
  opt = ScanOptions();
  opt.model.p_hit = 0.3;
  EXPECT_THROW(integ.integrate(grid, {0.1, 0.1, 0.1}, pts, opt), std::invalid_argument);
  EXPECT_THROW(integ.integrate(grid, {NAN, 0.1, 0.1}, pts, ScanOptions()), std::invalid_argument);
  OccupancyGrid other(GridGeometry({0, 0, 0}, {2, 1, 1}, 0.5));
  EXPECT_THROW(integ.integrate(other, {0.1, 0.1, 0.1}, pts, ScanOptions()), std::invalid_argument);
  // The same cell count in another shape (2 x 2 x 2 against 4 x 2 x 1): still refused, naming both shapes.
  OccupancyGrid reshaped(GridGeometry({0, 0, 0}, {2, 1, 0.5}, 0.5));
  ASSERT_EQ(reshaped.geometry().num_cells(), g.num_cells());
  try {
    integ.integrate(reshaped, {0.1, 0.1, 0.1}, pts, ScanOptions());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 x 2 x 2 grid used with a 4 x 2 x 1"), std::string::npos) << e.what();
  }
  try {
    opt = ScanOptions();
    opt.max_range = -2.5;
    opt.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("-2.5"), std::string::npos);
  }
}

}  // namespace
}  // namespace coexplore
