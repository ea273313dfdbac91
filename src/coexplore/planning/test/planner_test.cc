#include "coexplore/planning/planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tbb/global_control.h>

#include "coexplore/base/simd.h"
#include "coexplore/planning/test/test_support.h"

namespace coexplore {
namespace {

using testing::cell_box_distance2;
using testing::fill_box;
using testing::fill_free;
using testing::FunctionObjective;
using testing::UnknownCountObjective;

// Scores a viewpoint by how far along +x it is: the planner wants to go forward.
double forward_x(const Eigen::Isometry3d& pose) { return 10.0 + pose.translation().x(); }

// The closest approach (sphere clearance) of the chosen primitive to any cell
// in state `s`, sampled every millimetre.
double min_distance_to(const OccupancyGrid& g, const MotionPrimitive& p, CellState s) {
  double best = INFINITY;
  for (const Eigen::Vector3d& x : p.sample_positions(0.001))
    for (int64_t i = 0; i < g.num_cells(); ++i)
      if (g.state(i) == s) best = std::min(best, std::sqrt(cell_box_distance2(g.geometry(), i, x)));
  return best;
}

class PlannerTest : public ::testing::Test {
 protected:
  PlannerTest() : geo({0, 0, 0}, {9, 9, 3}, 0.3), g(geo) { fill_free(g); }
  GridGeometry geo;
  OccupancyGrid g;
  PlannerConfig cfg = PlannerConfig::PaperSim();
  /// Scores nothing: every primitive is uninformative.
  const FunctionObjective zero{[](const Eigen::Isometry3d&) { return 0.0; }};
  /// At the middle of the free grid, turning right.
  static RobotState turning_right() {
    RobotState s = RobotState::At({4.5, 4.5, 1.5}, 0.0);
    s.yaw_rate = -0.1;
    return s;
  }
};

TEST_F(PlannerTest, WallAheadChosenPrimitiveKeepsRadiusClear) {
  // Wall cells x in [4.8, 5.4), y >= 4.5: ahead and to the left. Going straight
  // grazes its corner (0.28 m < radius); turning right passes it.
  fill_box(g, {4.85, 4.55, 0}, {5.4, 9, 3}, testing::kOccLogOdds);
  const Planner planner(geo, cfg);
  const RobotState s = RobotState::At({3.25, 4.35, 1.5}, 0.0);
  const PlanResult r = planner.plan(g, s, FunctionObjective(forward_x));
  ASSERT_EQ(r.outcome, PlanOutcome::kBest);
  // The straight primitive (index 10 = v_z 0, yaw rate 0) would hit the wall.
  EXPECT_EQ(r.candidates[10].primitive.command().yaw_rate, 0.0);
  EXPECT_EQ(r.candidates[10].collision.reason, CollisionReason::kOccupied);
  EXPECT_GT(r.num_feasible_forward(), 0);
  EXPECT_LT(r.num_feasible_forward(), r.num_forward);
  EXPECT_TRUE(r.candidates[r.chosen].feasible());
  EXPECT_GT(min_distance_to(g, r.chosen_primitive(), CellState::kOccupied), cfg.collision.robot_radius);
  // Every feasible primitive keeps clear, not just the chosen one.
  for (int i = 0; i < r.num_forward; ++i) {
    if (r.candidates[i].feasible()) {
      EXPECT_GT(min_distance_to(g, r.candidates[i].primitive, CellState::kOccupied), 0.3) << i;
    }
  }
}

TEST_F(PlannerTest, UnknownAheadIsNotEntered) {
  OccupancyGrid partial(geo);
  // Known free except x >= 4.5, y >= 4.5 (ahead-left), which is unknown.
  for (int64_t i = 0; i < partial.num_cells(); ++i) {
    const Eigen::Vector3d c = geo.center(i);
    if (!(c.x() > 4.5 && c.y() > 4.5)) partial.set_log_odds(i, testing::kFreeLogOdds);
  }
  const Planner planner(geo, cfg);
  const RobotState s = RobotState::At({2.95, 4.35, 1.5}, 0.0);
  const PlanResult r = planner.plan(partial, s, FunctionObjective(forward_x));
  ASSERT_EQ(r.outcome, PlanOutcome::kBest);
  EXPECT_EQ(r.candidates[10].collision.reason, CollisionReason::kUnknown);
  EXPECT_GT(min_distance_to(partial, r.chosen_primitive(), CellState::kUnknown), 0.3);
  // With unknown space allowed, straight ahead wins.
  cfg.collision.unknown = UnknownPolicy::kFree;
  const PlanResult free_r = Planner(geo, cfg).plan(partial, s, FunctionObjective(forward_x));
  EXPECT_EQ(free_r.chosen_primitive().command().yaw_rate, 0.0);
}

TEST_F(PlannerTest, BoxedInTurnsInPlace) {
  fill_box(g, {0, 0, 0}, {9, 9, 3}, testing::kOccLogOdds);
  fill_box(g, {3.9, 3.9, 0.9}, {5.1, 5.1, 2.1}, testing::kFreeLogOdds);  // 1.5 m free pocket
  const Planner planner(geo, cfg);
  const RobotState s = RobotState::At({4.5, 4.5, 1.5}, 0.0);
  const PlanResult r = planner.plan(g, s, UnknownCountObjective());
  EXPECT_EQ(r.num_feasible_forward(), 0);
  ASSERT_EQ(r.outcome, PlanOutcome::kFallbackTurn);
  EXPECT_EQ(r.chosen_primitive().kind(), PrimitiveKind::kTurnInPlace);
  EXPECT_GT(r.chosen_primitive().command().yaw_rate, 0.0);  // equal scores: left first at rest
  EXPECT_GT(min_distance_to(g, r.chosen_primitive(), CellState::kOccupied), 0.3);
  // A score preferring to look right picks the right turn.
  const FunctionObjective look_right([](const Eigen::Isometry3d& p) { return 1.0 - p.linear()(1, 2); });
  const PlanResult rr = planner.plan(g, s, look_right);
  ASSERT_EQ(rr.outcome, PlanOutcome::kFallbackTurn);
  EXPECT_LT(rr.chosen_primitive().command().yaw_rate, 0.0);
}

TEST_F(PlannerTest, ZeroScoresEverywhereFlyStraightAndLevel) {
  cfg.when_uninformative = UninformativePolicy::kStraight;
  const Planner planner(geo, cfg);
  const RobotState s = turning_right();
  const PlanResult r = planner.plan(g, s, zero);
  EXPECT_EQ(r.num_feasible_forward(), r.num_forward);
  ASSERT_EQ(r.outcome, PlanOutcome::kUninformative);
  EXPECT_EQ(r.chosen_primitive().kind(), PrimitiveKind::kForward);
  EXPECT_EQ(r.chosen_primitive().command().yaw_rate, 0.0);
  EXPECT_EQ(r.chosen_primitive().command().v_z, 0.0);
  // One informative primitive, however little, wins over straight and level.
  const PlanResult one = planner.plan(g, s, FunctionObjective([](const Eigen::Isometry3d& p) {
    return p.translation().z() > 1.7 ? 1e-9 : 0.0;
  }));
  ASSERT_EQ(one.outcome, PlanOutcome::kBest);
  EXPECT_GT(one.chosen_primitive().command().v_z, 0.0);
}

// With nothing informative the robot heads for the ROI: a region to the left
// (+y) pulls the choice left, one to the right pulls it right.
TEST_F(PlannerTest, ZeroScoresEverywhereHeadForTheRoi) {
  const Planner planner(geo, cfg);
  ASSERT_EQ(cfg.when_uninformative, UninformativePolicy::kTowardRoi);  // the default
  const RobotState s = RobotState::At({3.0, 4.5, 1.5}, 0.0);
  auto mark_roi = [&](double y0, double y1) {
    for (int64_t i = 0; i < g.num_cells(); ++i) {
      const double y = geo.center(i).y();
      g.set_roi(i, y >= y0 && y < y1 && geo.center(i).x() > 6.0);
    }
  };
  mark_roi(7.5, 9.0);
  const PlanResult left = planner.plan(g, s, zero);
  ASSERT_EQ(left.outcome, PlanOutcome::kUninformative);
  EXPECT_GT(left.chosen_primitive().command().yaw_rate, 0.0);
  mark_roi(0.0, 1.5);
  const PlanResult right = planner.plan(g, s, zero);
  ASSERT_EQ(right.outcome, PlanOutcome::kUninformative);
  EXPECT_LT(right.chosen_primitive().command().yaw_rate, 0.0);
  // The chosen end is the closest feasible one to the ROI's centroid.
  const Eigen::Vector3d c(7.5, 0.75, 1.5);
  for (int i = 0; i < right.num_forward; ++i) {
    if (!right.candidates[i].feasible()) continue;
    EXPECT_LE((right.chosen_primitive().end_state().position - c).norm(),
              (right.candidates[i].primitive.end_state().position - c).norm() + 1e-9);
  }
}

// argmax, the paper read literally: the scores rank the primitives however
// small they are (ties to the lowest index), with min_informative_score only
// labelling the outcome.
TEST_F(PlannerTest, ArgmaxPolicyFliesTheBestScoreEvenBelowTheThreshold) {
  cfg.when_uninformative = UninformativePolicy::kArgmax;
  cfg.min_informative_score = 1.0;
  const Planner planner(geo, cfg);
  const RobotState s = RobotState::At({4.5, 4.5, 1.5}, 0.0);
  const FunctionObjective tiny_up([](const Eigen::Isometry3d& p) { return 1e-6 * p.translation().z(); });
  const PlanResult r = planner.plan(g, s, tiny_up);
  ASSERT_EQ(r.outcome, PlanOutcome::kUninformative);
  ASSERT_EQ(r.candidates[r.chosen].primitive.kind(), PrimitiveKind::kForward);
  for (int i = 0; i < r.num_forward; ++i) {
    if (r.candidates[i].feasible()) {
      EXPECT_LE(r.candidates[i].score, r.candidates[r.chosen].score) << i;
    }
  }
  EXPECT_GT(r.chosen_primitive().command().v_z, 0.0);
  // All zero: the first feasible forward primitive (ties go to the lowest index).
  const PlanResult z = planner.plan(g, s, zero);
  ASSERT_EQ(z.outcome, PlanOutcome::kUninformative);
  int first = -1;
  for (int i = 0; i < z.num_forward && first < 0; ++i)
    if (z.candidates[i].feasible()) first = i;
  EXPECT_EQ(z.chosen, first);
  // Above the threshold it is the plain best.
  cfg.min_informative_score = 0.0;
  EXPECT_EQ(Planner(geo, cfg).plan(g, s, tiny_up).outcome, PlanOutcome::kBest);
}

TEST_F(PlannerTest, ZeroScoresEverywhereTurnInPlaceUnderTurnPolicy) {
  cfg.when_uninformative = UninformativePolicy::kTurn;
  const Planner planner(geo, cfg);
  const RobotState s = turning_right();
  const PlanResult r = planner.plan(g, s, zero);
  EXPECT_EQ(r.num_feasible_forward(), r.num_forward);
  ASSERT_EQ(r.outcome, PlanOutcome::kFallbackTurn);
  EXPECT_LT(r.chosen_primitive().command().yaw_rate, 0.0);  // keeps the current turn direction
}

// Once turning, the robot keeps turning the same way even when the other turn
// scores higher: choosing by score each second rocks it left and right in
// front of a wall for ever.
TEST_F(PlannerTest, BoxedInKeepsTurningTheSameWay) {
  fill_box(g, {0, 0, 0}, {9, 9, 3}, testing::kOccLogOdds);
  fill_box(g, {3.9, 3.9, 0.9}, {5.1, 5.1, 2.1}, testing::kFreeLogOdds);
  const Planner planner(geo, cfg);
  const FunctionObjective look_right([](const Eigen::Isometry3d& p) { return 1.0 - p.linear()(1, 2); });
  RobotState s = RobotState::At({4.5, 4.5, 1.5}, 0.0);
  s.yaw_rate = 0.25;
  const PlanResult r = planner.plan(g, s, look_right);
  ASSERT_EQ(r.outcome, PlanOutcome::kFallbackTurn);
  EXPECT_GT(r.chosen_primitive().command().yaw_rate, 0.0);
  s.yaw_rate = -0.25;
  EXPECT_LT(planner.plan(g, s, look_right).chosen_primitive().command().yaw_rate, 0.0);
}

TEST_F(PlannerTest, NoSafeMotionReturnsHoverFlagged) {
  fill_box(g, {4.85, 0, 0}, {5.4, 9, 3}, testing::kOccLogOdds);  // wall face at x = 4.8
  RobotState s = RobotState::At({4.45, 4.5, 1.5}, 0.0);        // 0.05 m clearance
  s.v_x = 0.75;                                                 // braking covers 0.19 m
  const PlanResult r = Planner(geo, cfg).plan(g, s, UnknownCountObjective());
  EXPECT_EQ(r.outcome, PlanOutcome::kNoSafeMotion);
  EXPECT_EQ(r.chosen_primitive().kind(), PrimitiveKind::kHover);
  EXPECT_FALSE(r.candidates[r.chosen].feasible());
  // At rest at the same spot hovering is fine.
  s.v_x = 0.0;
  const PlanResult rest = Planner(geo, cfg).plan(g, s, zero);
  EXPECT_EQ(rest.outcome, PlanOutcome::kFallbackTurn);
}

TEST_F(PlannerTest, ScoresEveryFeasibleForwardPrimitiveOnly) {
  fill_box(g, {4.85, 4.55, 0}, {5.4, 9, 3}, testing::kOccLogOdds);
  const PlanResult r = Planner(geo, cfg).plan(g, RobotState::At({3.25, 4.35, 1.5}, 0.0),
                                              FunctionObjective(forward_x));
  ASSERT_EQ(r.candidates.size(), 24u);
  for (int i = 0; i < r.num_forward; ++i) {
    EXPECT_EQ(r.candidates[i].scored(), r.candidates[i].feasible()) << i;
    if (r.candidates[i].scored()) {
      EXPECT_DOUBLE_EQ(r.candidates[i].score, forward_x(r.candidates[i].primitive.end_viewpoint()));
      EXPECT_LE(r.candidates[i].score, r.chosen_score());
    }
  }
  for (size_t i = r.num_forward; i < r.candidates.size(); ++i) EXPECT_FALSE(r.candidates[i].scored());
  // Measured (a plan takes time), not a limit.
  EXPECT_GT(r.planning_ms, 0.0);
  EXPECT_TRUE(std::isfinite(r.planning_ms));
}

TEST_F(PlannerTest, TiesGoToTheLowestIndex) {
  const PlanResult r = Planner(geo, cfg).plan(g, RobotState::At({4.5, 4.5, 1.5}, 0.0),
                                              FunctionObjective([](const Eigen::Isometry3d&) { return 1.0; }));
  EXPECT_EQ(r.outcome, PlanOutcome::kBest);
  EXPECT_EQ(r.chosen, 0);
  // Ties on |end yaw|: left and right mirror images; the lower index wins.
  const PlanResult m = Planner(geo, cfg).plan(
      g, RobotState::At({4.5, 4.5, 1.5}, 0.0), FunctionObjective([](const Eigen::Isometry3d& p) {
        return std::round(1e6 * std::fabs(p.linear()(1, 2))) + 0.0 * p.translation().z();
      }));
  EXPECT_EQ(m.chosen, 0);
}

TEST_F(PlannerTest, SameInputsSameChoice) {
  OccupancyGrid partial(geo);
  fill_box(partial, {0, 0, 0}, {5.0, 9, 3}, testing::kFreeLogOdds);
  fill_box(partial, {3.0, 6.0, 0}, {4.0, 7.0, 3}, testing::kOccLogOdds);
  RobotState s = RobotState::At({2.0, 4.0, 1.4}, 0.3);
  s.v_x = 0.5;
  s.yaw_rate = 0.1;
  const UnknownCountObjective obj;
  // One thread and the scalar code against every core and the AVX2 builds.
  PlanResult a;
  {
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const bool was = simd::set_avx2(false);
    a = Planner(geo, cfg).plan(partial, s, obj);
    simd::set_avx2(was);
  }
  const tbb::global_control many(tbb::global_control::max_allowed_parallelism, 4);
  const PlanResult b = Planner(geo, cfg).plan(partial, s, obj);
  ASSERT_EQ(a.outcome, PlanOutcome::kBest);
  EXPECT_EQ(a.chosen, b.chosen);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].feasible(), b.candidates[i].feasible());
    EXPECT_TRUE(a.candidates[i].score == b.candidates[i].score ||
                (!a.candidates[i].scored() && !b.candidates[i].scored()));
  }
  EXPECT_GT(a.chosen_score(), 0.0);
}

TEST_F(PlannerTest, BadInputsThrow) {
  const Planner planner(geo, cfg);
  const UnknownCountObjective obj;
  EXPECT_THROW(planner.plan(g, RobotState::At({9.5, 4, 1}, 0), obj), std::invalid_argument);
  fill_box(g, {1, 1, 1}, {1.3, 1.3, 1.3}, testing::kOccLogOdds);
  EXPECT_THROW(planner.plan(g, RobotState::At({1.05, 1.05, 1.05}, 0), obj), std::invalid_argument);
  RobotState nan_state = RobotState::At({4, 4, 1}, 0);
  nan_state.v_x = NAN;
  EXPECT_THROW(planner.plan(g, nan_state, obj), std::invalid_argument);
  OccupancyGrid other(GridGeometry({0, 0, 0}, {6, 6, 3}, 0.3));
  fill_free(other);
  EXPECT_THROW(planner.plan(other, RobotState::At({3, 3, 1.5}, 0), obj), std::invalid_argument);
  const FunctionObjective nan_obj([](const Eigen::Isometry3d&) { return NAN; });
  EXPECT_THROW(planner.plan(g, RobotState::At({4, 4, 1.5}, 0), nan_obj), std::runtime_error);
}

// A start state moving faster than kStartStateFactor times the library's
// fastest commands (or accelerating past that speed within a blend) is refused,
// naming the member and its value; one at the bound plans.
TEST_F(PlannerTest, RefusesAStartBeyondTheSpeedBound) {
  const Planner planner(geo, cfg);
  const UnknownCountObjective obj;
  const double v = kStartStateFactor * 0.75, w = kStartStateFactor * 0.25, tau = cfg.primitives.blend_time;
  struct Case {
    double RobotState::*member;
    double bound;
    const char* name;
  };
  for (const Case& c : {Case{&RobotState::v_x, v, "v_x"}, Case{&RobotState::v_z, v, "v_z"},
                        Case{&RobotState::yaw_rate, w, "yaw_rate"}, Case{&RobotState::a_x, v / tau, "a_x"},
                        Case{&RobotState::a_z, v / tau, "a_z"}, Case{&RobotState::yaw_accel, w / tau, "yaw_accel"}}) {
    for (double sign : {1.0, -1.0}) {
      RobotState s = RobotState::At({4.5, 4.5, 1.5}, 0.0);
      s.*c.member = sign * c.bound;
      EXPECT_NO_THROW(planner.plan(g, s, obj)) << c.name << " " << s.*c.member;
      s.*c.member = sign * c.bound * (1 + 1e-9);
      try {
        planner.plan(g, s, obj);
        ADD_FAILURE() << c.name << " " << s.*c.member << ": no exception";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(std::string(c.name) + " = "), std::string::npos) << e.what();
      }
    }
  }
  RobotState s = RobotState::At({4.5, 4.5, 1.5}, 0.0);
  s.v_z = 1e6;  // what hung the planner: 10^7 collision samples per primitive
  EXPECT_THROW(planner.plan(g, s, obj), std::invalid_argument);
  // With no blend the accelerations are never used, and any finite one plans.
  PlannerConfig no_blend = cfg;
  no_blend.primitives.blend_time = 0.0;
  s = RobotState::At({4.5, 4.5, 1.5}, 0.0);
  s.a_x = 1e9;
  EXPECT_NO_THROW(Planner(geo, no_blend).plan(g, s, obj));
}

TEST(PlannerConfig, Validation) {
  const GridGeometry geo({0, 0, 0}, {3, 3, 3}, 0.3);
  PlannerConfig c;
  EXPECT_DOUBLE_EQ(c.planning_rate_hz, 1.0);
  EXPECT_DOUBLE_EQ(c.mapping_rate_hz, 10.0);
  EXPECT_NO_THROW(c.validate());
  c.planning_rate_hz = 0.0;
  EXPECT_THROW(Planner(geo, c), std::invalid_argument);
  c.planning_rate_hz = 0.25;  // 4 s period > 2 s primitives
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = PlannerConfig{};
  c.mapping_rate_hz = -10;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = PlannerConfig{};
  c.primitives.yaw_rates.clear();
  EXPECT_THROW(Planner(geo, c), std::invalid_argument);
  EXPECT_EQ(PlannerConfig::PaperHw().primitives.num_forward(), 15u);
}

}  // namespace
}  // namespace coexplore
