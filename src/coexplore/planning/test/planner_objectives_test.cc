// The planner with the real objectives (CSQMI, ROI-CSQMI, OAVI): the scenario
// of the paper's figure 3 in 3D. Robot at (4, 7.5, 1.5) facing +x. The ROI
// (x 6.6-9, y 9.6-11.4) lies ahead-left, unknown, just in front of an observed
// obstacle (y 11.4-12) that hid it from the human; a much larger unknown
// region without ROI (x 4.5-15, y 0-6.6) lies to the right; the rest is free.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <tbb/global_control.h>

#include "coexplore/base/simd.h"
#include "coexplore/objective/objective.h"
#include "coexplore/planning/planner.h"
#include "coexplore/planning/test/test_support.h"
#include "coexplore/sensor/depth_camera.h"

namespace coexplore {
namespace {

// Log-odds of the observed free cells: confidently free (p = 0.018). With
// OctoMap's clamp (l = -1.99, p = 0.12) every free cell keeps 0.53 bits, and
// CSQMI then values a long corridor of such cells about as much as unknown
// space (a property of the objective under clamping, not of the planner), which
// would make this scene test the clamp rather than the ROI.
constexpr float kKnownFree = -4.0f;

bool in_box(const Eigen::Vector3d& c, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (c.array() >= lo.array()).all() && (c.array() <= hi.array()).all();
}

class HiddenRoiScene : public ::testing::Test {
 protected:
  HiddenRoiScene() : geo({0, 0, 0}, {15, 15, 3}, 0.3), map(geo) {
    const Eigen::Vector3d roi_lo(6.6, 9.6, 0.0), roi_hi(9.0, 11.4, 3.0);
    const Eigen::Vector3d obs_lo(6.6, 11.4, 0.0), obs_hi(9.0, 12.0, 3.0);
    const Eigen::Vector3d right_lo(4.5, 0.0, 0.0), right_hi(15.0, 6.6, 3.0);
    std::vector<int64_t> obstacle;
    for (int64_t i = 0; i < map.num_cells(); ++i) {
      const Eigen::Vector3d c = geo.center(i);
      if (in_box(c, obs_lo, obs_hi)) {
        map.set_log_odds(i, testing::kOccLogOdds);
        obstacle.push_back(i);
      } else if (in_box(c, roi_lo, roi_hi)) {
        map.set_roi(i, true);  // unknown
      } else if (!in_box(c, right_lo, right_hi)) {
        map.set_log_odds(i, kKnownFree);
      }
    }
    // Eq. 1 as the human's rays onto the obstacle would have left it.
    for (int64_t i = 0; i < map.num_cells(); ++i) {
      if (!map.roi(i) && !in_box(geo.center(i), obs_lo, obs_hi)) continue;
      for (int64_t o : obstacle) map.lower_distance(i, float((geo.center(i) - geo.center(o)).norm()));
    }
  }

  PlanResult plan_with(const std::string& name) const {
    const auto objective = make_objective(name, ObjectiveParams{}, DepthCamera::D455(5.0, 2), geo);
    const Planner planner(geo, PlannerConfig::PaperSim());
    return planner.plan(map, RobotState::At({4.0, 7.5, 1.5}, 0.0), *objective);
  }

  GridGeometry geo;
  OccupancyGrid map;
};

TEST_F(HiddenRoiScene, RoiAwareObjectivesTurnLeftCsqmiDoesNot) {
  const PlanResult csqmi = plan_with("csqmi");
  const PlanResult roi = plan_with("roi_csqmi");
  const PlanResult oavi = plan_with("oavi");
  for (const PlanResult* r : {&csqmi, &roi, &oavi}) {
    ASSERT_EQ(r->outcome, PlanOutcome::kBest);
    EXPECT_EQ(r->num_feasible_forward(), r->num_forward);
  }
  EXPECT_GT(roi.chosen_primitive().command().yaw_rate, 0.0) << roi.chosen_primitive().describe();
  EXPECT_GT(oavi.chosen_primitive().command().yaw_rate, 0.0) << oavi.chosen_primitive().describe();
  EXPECT_LE(csqmi.chosen_primitive().command().yaw_rate, 0.0) << csqmi.chosen_primitive().describe();
  // The ordering is robust, not a near tie: ROI-CSQMI's best left turn beats its
  // best right turn clearly, and CSQMI's best right turn beats its best left turn.
  auto best_side = [](const PlanResult& r, bool left) {
    double b = -INFINITY;
    for (int i = 0; i < r.num_forward; ++i) {
      const double w = r.candidates[i].primitive.command().yaw_rate;
      if ((left && w > 0) || (!left && w < 0)) b = std::max(b, r.candidates[i].score);
    }
    return b;
  };
  EXPECT_GT(best_side(roi, true), 1.2 * best_side(roi, false));
  EXPECT_GT(best_side(oavi, true), 1.2 * best_side(oavi, false));
  EXPECT_GT(best_side(csqmi, false), 1.05 * best_side(csqmi, true));
}

// The same plan, bit for bit, on one thread with the scalar code and on every
// core with the AVX2 builds (where the CPU has them).
TEST_F(HiddenRoiScene, RealObjectivesAreDeterministic) {
  for (const char* name : {"csqmi", "roi_csqmi", "oavi"}) {
    PlanResult a;
    {
      const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      const bool was = simd::set_avx2(false);
      a = plan_with(name);
      simd::set_avx2(was);
    }
    const tbb::global_control many(tbb::global_control::max_allowed_parallelism, 4);
    const PlanResult b = plan_with(name);
    EXPECT_EQ(a.chosen, b.chosen) << name;
    for (size_t i = 0; i < a.candidates.size(); ++i) {
      if (a.candidates[i].scored()) {
        EXPECT_EQ(a.candidates[i].score, b.candidates[i].score) << name << i;
      }
    }
  }
}

}  // namespace
}  // namespace coexplore
