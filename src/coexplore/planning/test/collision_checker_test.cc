#include "coexplore/planning/collision_checker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "coexplore/planning/primitive_library.h"
#include "coexplore/planning/test/test_support.h"

namespace coexplore {
namespace {

using testing::cell_box_distance2;
using testing::fill_box;
using testing::fill_free;

// Brute force over every cell of the grid plus a ring of outside cells:
// occupied cells within r_occ block, unknown ones and the faces within r.
CollisionReason brute_force(const OccupancyGrid& g, const Eigen::Vector3d& p, double r_occ, double r,
                            bool unknown_blocks) {
  const GridGeometry& geo = g.geometry();
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    const CellState s = g.state(i);
    const double d2 = cell_box_distance2(geo, i, p);
    if (s == CellState::kOccupied && d2 <= r_occ * r_occ) return CollisionReason::kOccupied;
    if (unknown_blocks && s == CellState::kUnknown && d2 <= r * r) return CollisionReason::kUnknown;
  }
  // Outside cells tile the space beyond each face: the sphere touches one
  // exactly when it reaches the face.
  for (int a = 0; a < (geo.is_planar() ? 2 : 3); ++a)
    if (p[a] - geo.min()[a] <= r || geo.max()[a] - p[a] <= r) return CollisionReason::kOutOfBounds;
  return CollisionReason::kNone;
}

// Two samples s = res / 2 apart straddling an obstacle's vertical edge: both
// are sqrt(h^2 + (s/2)^2) from the edge, the point midway between them only h.
// A sphere moving between them comes within h, so with h just under r the
// pair must fail even though each sample alone clears r; with h a little
// over r (samples beyond the checked radius) it passes, and the midway point
// clears r.
TEST(CollisionChecker, CheckedRadiusCoversTheGapBetweenSamples) {
  const GridGeometry geo({0, 0, 0}, {3, 3, 2.4}, 0.3);
  OccupancyGrid g(geo);
  for (int64_t i = 0; i < g.num_cells(); ++i) g.set_log_odds(i, -2.0f);
  g.set_log_odds(geo.linear(CellIndex(5, 5, 4)), 2.0f);  // box [1.5, 1.8]^2 x [1.2, 1.5]
  CollisionConfig cfg;
  cfg.robot_radius = 0.3;
  cfg.safety_margin = 0.0;
  const CollisionChecker chk(geo, cfg);
  const double s = 0.5 * geo.resolution(), r = cfg.robot_radius;
  const Eigen::Vector3d edge(1.8, 1.8, 1.35), n(M_SQRT1_2, M_SQRT1_2, 0), t(M_SQRT1_2, -M_SQRT1_2, 0);
  auto pair_feasible = [&](double h) {
    const Eigen::Vector3d samples[2] = {edge + h * n + 0.5 * s * t, edge + h * n - 0.5 * s * t};
    EXPECT_NEAR(std::sqrt(testing::cell_box_distance2(geo, geo.linear(CellIndex(5, 5, 4)), samples[0])),
                std::hypot(h, 0.5 * s), 1e-12);
    return chk.check_samples(g, samples, {}).feasible();
  };
  EXPECT_GT(std::hypot(r - 1e-4, 0.5 * s), r);  // each sample alone clears r...
  EXPECT_FALSE(pair_feasible(r - 1e-4));        // ...but the sphere between them would not
  EXPECT_TRUE(pair_feasible(r + 2e-3));
  EXPECT_NEAR(chk.checked_radius(), std::hypot(r, 0.5 * s) + 1e-3, 1e-12);
}

TEST(CollisionChecker, MatchesBruteForceOnRandomMaps) {
  std::mt19937_64 rng(7);
  int blocked = 0, n = 0;
  int k_cfg = 0;
  for (double radius : {0.1, 0.3, 0.45, 0.7}) {
    for (bool planar : {false, true}) {
      const GridGeometry geo = planar ? GridGeometry::Planar({0, 0}, {3, 3}, 0.3)
                                      : GridGeometry({0, 0, 0}, {3, 3, 2.4}, 0.3);
      OccupancyGrid g(geo);
      std::uniform_real_distribution<double> u(0, 1);
      for (int64_t i = 0; i < g.num_cells(); ++i) {
        const double x = u(rng);
        if (x < 0.03) g.set_log_odds(i, 2.0f);
        else if (x < 0.06) continue;  // unknown
        else g.set_log_odds(i, -2.0f);
      }
      for (bool unknown_blocks : {true, false}) {
        CollisionConfig cfg;
        cfg.robot_radius = radius;
        cfg.safety_margin = (k_cfg++ % 2) * 0.15;  // with and without a margin
        cfg.unknown = unknown_blocks ? UnknownPolicy::kBlocked : UnknownPolicy::kFree;
        const CollisionChecker chk(geo, cfg);
        for (int k = 0; k < 400; ++k) {
          Eigen::Vector3d p(u(rng) * 3, u(rng) * 3, planar ? 0.15 : u(rng) * 2.4);
          const Eigen::Vector3d one[1] = {p};
          const CollisionResult r = chk.check_samples(g, one, {});
          const CollisionReason ref =
              brute_force(g, p, chk.checked_radius(), chk.body_radius(), unknown_blocks);
          EXPECT_EQ(r.feasible(), ref == CollisionReason::kNone)
              << "r=" << radius << " planar=" << planar << " p=" << p.transpose()
              << " got " << to_string(r.reason) << " ref " << to_string(ref);
          blocked += !r.feasible();
          ++n;
        }
      }
    }
  }
  EXPECT_GT(blocked, n / 10);
  EXPECT_LT(blocked, n - n / 10);
}

TEST(CollisionChecker, SpacingIsAtMostHalfACell) {
  const CollisionChecker chk(GridGeometry({0, 0, 0}, {3, 3, 3}, 0.3), {});
  EXPECT_DOUBLE_EQ(chk.effective_spacing(1.0), 0.15);
  EXPECT_DOUBLE_EQ(chk.effective_spacing(0.1), 0.1);
}

class WallFixture : public ::testing::Test {
 protected:
  WallFixture() : geo({0, 0, 0}, {9, 9, 3}, 0.3), g(geo) {
    fill_free(g);
    fill_box(g, {4.85, 0, 0}, {5.4, 9, 3}, testing::kOccLogOdds);  // wall at x in [4.8, 5.4)
  }
  GridGeometry geo;
  OccupancyGrid g;
};

TEST_F(WallFixture, StraightIntoWallIsInfeasibleAwayIsFeasible) {
  const CollisionChecker chk(geo, {});
  const RobotState s = RobotState::At({3.75, 4.5, 1.5}, 0.0);
  const MotionPrimitive into(s, {0.75, 0, 0}, 2.0, 0.0);  // ends at x = 5.25
  const CollisionResult r = chk.check(g, into, 0.15);
  EXPECT_EQ(r.reason, CollisionReason::kOccupied);
  // The sample that fails is the first whose checked sphere reaches the wall face x = 4.8.
  const RobotState fail = into.state_at(r.time);
  const double rc = chk.checked_radius();
  EXPECT_GE(fail.position.x(), 4.8 - rc - 1e-9);
  EXPECT_LT(fail.position.x(), 4.8 - rc + 0.15 + 1e-9);
  const MotionPrimitive away(RobotState::At({3.75, 4.5, 1.5}, M_PI), {0.75, 0, 0}, 2.0, 0.0);
  EXPECT_TRUE(chk.check(g, away, 0.15).feasible());
}

TEST_F(WallFixture, UnknownAheadFollowsPolicy) {
  fill_box(g, {0, 0, 0}, {9, 9, 3}, testing::kFreeLogOdds);
  OccupancyGrid fresh(geo);
  fill_box(fresh, {0, 0, 0}, {4.5, 9, 3}, testing::kFreeLogOdds);  // unknown for x > 4.5
  const MotionPrimitive p(RobotState::At({3.0, 4.5, 1.5}, 0.0), {0.75, 0, 0}, 2.0, 0.0);
  CollisionConfig cfg;
  EXPECT_EQ(CollisionChecker(geo, cfg).check(fresh, p, 0.15).reason, CollisionReason::kUnknown);
  cfg.unknown = UnknownPolicy::kFree;
  EXPECT_TRUE(CollisionChecker(geo, cfg).check(fresh, p, 0.15).feasible());
}

TEST_F(WallFixture, LeavingTheMapIsInfeasible) {
  const CollisionChecker chk(geo, {});
  const MotionPrimitive p(RobotState::At({3.0, 0.9, 1.5}, -M_PI / 2), {0.75, 0, 0}, 2.0, 0.0);
  EXPECT_EQ(chk.check(g, p, 0.15).reason, CollisionReason::kOutOfBounds);
  const MotionPrimitive up(RobotState::At({2.0, 4.5, 2.2}, 0), {0.3, 0.5, 0}, 2.0, 0.0);
  EXPECT_EQ(chk.check(g, up, 0.15).reason, CollisionReason::kOutOfBounds);
}

TEST(CollisionChecker, StartFootprintCountsAsFree) {
  const GridGeometry geo({0, 0, 0}, {6, 6, 3}, 0.3);
  OccupancyGrid g(geo);
  fill_free(g);
  const Eigen::Vector3d p(3.0, 3.0, 1.5);  // on cell corners: touches 8 cells at r = 0.3 and more
  // The robot's own cells were never observed (e.g. below the sensor's min range).
  OccupancyGrid holes(geo);
  for (int64_t i = 0; i < holes.num_cells(); ++i)
    if (testing::cell_box_distance2(geo, i, p) > 0.3 * 0.3) holes.set_log_odds(i, -2.0f);
  CollisionConfig cfg;
  const CollisionChecker chk(geo, cfg);
  const PrimitiveLibrary lib(PrimitiveLibraryConfig::PaperSim());
  const RobotState s = RobotState::At(p, 0.0);
  EXPECT_TRUE(chk.check(holes, lib.hover(s), 0.15).feasible());
  EXPECT_TRUE(chk.check(holes, lib.turn_in_place(s)[0], 0.15).feasible());
  EXPECT_GE(chk.footprint(p).size(), 8u);
  cfg.start_footprint_free = false;
  EXPECT_EQ(CollisionChecker(geo, cfg).check(holes, lib.hover(s), 0.15).reason, CollisionReason::kUnknown);
}

// A robot that finds itself inside the margin of a wall (0.40 m from it:
// beyond the body radius 0.310 m, within the checked 0.460 m) may hover, turn
// and back away, but not approach or slide along the wall; a robot whose body
// touches a never-seen cell may still fly through it.
TEST(CollisionChecker, InsideTheMarginTheRobotMayOnlyRecede) {
  const GridGeometry geo({0, 0, 0}, {9, 9, 3}, 0.3);
  OccupancyGrid g(geo);
  fill_free(g);
  fill_box(g, {4.85, 0, 0}, {5.4, 9, 3}, testing::kOccLogOdds);  // wall face at x = 4.8
  const CollisionChecker chk(geo, {});
  ASSERT_NEAR(chk.body_radius(), std::hypot(0.3, 0.075) + 1e-3, 1e-12);
  const PrimitiveLibrary lib(PrimitiveLibraryConfig::PaperSim());
  const RobotState facing = RobotState::At({4.4, 4.5, 1.5}, 0.0);  // 0.40 m from the face
  const StartExemption e = chk.start_exemption(facing.position);
  auto in_wall = [&](const CellIndex& c) { return g.state(geo.linear(c)) == CellState::kOccupied; };
  EXPECT_TRUE(std::none_of(e.body.begin(), e.body.end(), in_wall));
  EXPECT_TRUE(std::any_of(e.margin.begin(), e.margin.end(), in_wall));
  EXPECT_TRUE(chk.check(g, lib.hover(facing), 0.15).feasible());
  EXPECT_TRUE(chk.check(g, lib.turn_in_place(facing)[0], 0.15).feasible());
  EXPECT_EQ(chk.check(g, MotionPrimitive(facing, {0.3, 0, 0}, 2.0, 0.0), 0.15).reason,
            CollisionReason::kOccupied);  // towards the wall
  const RobotState away = RobotState::At({4.4, 4.5, 1.5}, M_PI);
  EXPECT_TRUE(chk.check(g, MotionPrimitive(away, {0.75, 0, 0}, 2.0, 0.0), 0.15).feasible());
  const RobotState along = RobotState::At({4.4, 4.5, 1.5}, M_PI_2);
  EXPECT_EQ(chk.check(g, MotionPrimitive(along, {0.75, 0, 0}, 2.0, 0.0), 0.15).reason,
            CollisionReason::kOccupied);
  // An unseen cell the body covers at the start does not block.
  const RobotState open = RobotState::At({2.0, 4.5, 1.5}, 0.0);
  const CellIndex ahead = geo.cell_of(Eigen::Vector3d(2.25, 4.5, 1.5));
  OccupancyGrid unknown_ahead(geo);
  for (int64_t i = 0; i < g.num_cells(); ++i)
    if (i != geo.linear(ahead)) unknown_ahead.set_log_odds(i, g.log_odds_data()[i]);
  const MotionPrimitive go(open, {0.75, 0, 0}, 2.0, 0.0);
  EXPECT_TRUE(chk.check(unknown_ahead, go, 0.15).feasible());
  CollisionConfig strict;
  strict.start_footprint_free = false;
  EXPECT_EQ(CollisionChecker(geo, strict).check(unknown_ahead, go, 0.15).reason, CollisionReason::kUnknown);
}

TEST(CollisionChecker, StartValidation) {
  const GridGeometry geo({0, 0, 0}, {6, 6, 3}, 0.3);
  OccupancyGrid g(geo);
  fill_free(g);
  fill_box(g, {1, 1, 1}, {1.3, 1.3, 1.3}, testing::kOccLogOdds);
  const CollisionChecker chk(geo, {});
  EXPECT_NO_THROW(chk.validate_start(g, {3, 3, 1.5}));
  EXPECT_THROW(chk.validate_start(g, {-0.1, 3, 1.5}), std::invalid_argument);
  EXPECT_THROW(chk.validate_start(g, {3, 3, 3.0}), std::invalid_argument);
  EXPECT_THROW(chk.validate_start(g, {NAN, 3, 1.5}), std::invalid_argument);
  try {
    chk.validate_start(g, {1.05, 1.05, 1.05});
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle"), std::string::npos) << e.what();
  }
  CollisionConfig bad;
  bad.robot_radius = 0.0;
  EXPECT_THROW(CollisionChecker(geo, bad), std::invalid_argument);
  for (double m : {-0.01, std::nan(""), 1e9}) {
    CollisionConfig neg;
    neg.safety_margin = m;
    EXPECT_THROW(CollisionChecker(geo, neg), std::invalid_argument) << m;
  }
}

// The full study's contact (two_walls): a 0.4 m wall whose end x = 0.8 lies
// inside the cell [0.6, 0.9), which grazing rays left free; the map holds
// the wall from x = 0.9 on. A robot at (0.72, 0.27 past the face) is 0.28 m
// from the true corner. Without a margin the checker accepts it (the nearest
// occupied cell is 0.325 m away); half a cell of margin rejects it, and any
// accepted position keeps the robot radius from an end anywhere in the
// free half of that cell.
TEST(CollisionChecker, SafetyMarginKeepsTheSphereOffAWallEndInsideAFreeCell) {
  const GridGeometry geo({-3, -3, 0}, {3, 3, 3}, 0.3);
  OccupancyGrid g(geo);
  fill_free(g);
  fill_box(g, {0.9, -0.6, 0}, {3.0, -0.3, 3}, testing::kOccLogOdds);  // map: cells x >= 0.9, y in [-0.6, -0.3)
  const Eigen::Vector3d p(0.72, -0.03, 1.35), corner(0.8, -0.3, 1.35);
  EXPECT_LT((p - corner).head<2>().norm(), 0.3);
  CollisionConfig none;
  none.safety_margin = 0.0;
  EXPECT_TRUE(CollisionChecker(geo, none).check_samples(g, std::span(&p, 1), {}).feasible());
  const CollisionConfig def;  // the default margin, half a 0.3 m cell
  const CollisionChecker chk(geo, def);
  EXPECT_DOUBLE_EQ(def.safety_margin, 0.15);
  EXPECT_NEAR(chk.checked_radius(), std::hypot(0.3, 0.075) + 1e-3 + 0.15, 1e-12);
  EXPECT_EQ(chk.check_samples(g, std::span(&p, 1), {}).reason, CollisionReason::kOccupied);
  // Every position the checker accepts on a fine lattice clears the true
  // wall (ending anywhere in x >= 0.75) by the robot radius.
  int accepted = 0;
  for (double x = -1.0; x <= 1.0; x += 0.01)
    for (double y = -0.2; y <= 1.0; y += 0.01) {
      const Eigen::Vector3d q(x, y, 1.35);
      if (!chk.check_samples(g, std::span(&q, 1), {}).feasible()) continue;
      ++accepted;
      const double dx = std::max(0.75 - x, 0.0), dy = std::max(y - (-0.3), 0.0);
      EXPECT_GT(std::hypot(dx, dy), 0.3) << x << " " << y;
    }
  EXPECT_GT(accepted, 1000);
}

TEST(CollisionChecker, PlanarMapRejectsVerticalMotion) {
  const GridGeometry geo = GridGeometry::Planar({0, 0}, {6, 6}, 0.3);
  OccupancyGrid g(geo);
  fill_free(g);
  const CollisionChecker chk(geo, {});
  const RobotState s = RobotState::At({3, 3, 0.15}, 0.0);
  EXPECT_TRUE(chk.check(g, MotionPrimitive(s, {0.75, 0, 0.25}, 2, 0.5), 0.15).feasible());
  EXPECT_EQ(chk.check(g, MotionPrimitive(s, {0.75, 0.25, 0}, 2, 0.5), 0.15).reason,
            CollisionReason::kVerticalInPlanarMap);
}

}  // namespace
}  // namespace coexplore

namespace coexplore {
namespace {

TEST(CollisionChecker, CoarseStepRequestStillSamplesEveryHalfCell) {
  const GridGeometry geo({0, 0, 0}, {9, 9, 3}, 0.3);
  OccupancyGrid g(geo);
  testing::fill_free(g);
  testing::fill_box(g, {4.85, 0, 0}, {5.0, 9, 3}, testing::kOccLogOdds);  // one cell thick: x in [4.8, 5.1)
  CollisionConfig cfg;
  cfg.robot_radius = 0.1;
  cfg.safety_margin = 0.0;
  const CollisionChecker chk(geo, cfg);
  // Samples 1 m apart (x = 2.6, 3.6, 4.6, 5.6) would straddle the wall.
  const MotionPrimitive p(RobotState::At({2.6, 4.5, 1.5}, 0.0), {0.75, 0, 0}, 4.0, 0.0);
  const CollisionResult r = chk.check(g, p, 1.0);
  EXPECT_EQ(r.reason, CollisionReason::kOccupied);
  // The raw samples at the coarse step would have missed it.
  const auto coarse = p.sample_positions(1.0);
  EXPECT_TRUE(chk.check_samples(g, coarse, {}).feasible());
}

}  // namespace
}  // namespace coexplore
