// Clamped cells are certain for the objectives (ObjectiveParams::clamped_cells_certain,
// the lead's decision documented in params.h), and the exact truncation of a
// beam at a certain-occupied cell.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coexplore/map/entropy.h"
#include "coexplore/map/occupancy_model.h"
#include "coexplore/map/ray_caster.h"
#include "coexplore/objective/evaluate.h"
#include "coexplore/objective/objective.h"
#include "coexplore/objective/test/test_objectives.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

using testing::kAllObjectives;
using testing::make_test_objective;

GridGeometry geometry() { return GridGeometry({0, 0, 0}, {9, 9, 3}, 0.3); }

// Every cell missed `misses` times with OctoMap's model (the map layer's own
// clamped update), all in the ROI; misses = 0 leaves every cell unknown.
OccupancyGrid missed(const GridGeometry& g, int misses) {
  const OccupancyModel model;
  OccupancyGrid m(g);
  for (int64_t i = 0; i < m.num_cells(); ++i) {
    for (int k = 0; k < misses; ++k) m.add_log_odds(i, model.l_miss());
    m.set_roi(i, true);
  }
  return m;
}

TEST(ClampedCells, CellOccupancyAtTheClampingBounds) {
  const OccupancyModel model;
  const ClampRule on = ClampRule::from(ObjectiveParams{}, model);
  ObjectiveParams off_params;
  off_params.clamped_cells_certain = false;
  const ClampRule off = ClampRule::from(off_params, model);
  // The map stores float(logit(p_min)) and float(logit(p_max)).
  EXPECT_EQ(cell_occupancy(model.l_min(), on).o, 0.0);
  EXPECT_EQ(cell_occupancy(model.l_min(), on).entropy, 0.0);
  EXPECT_EQ(cell_occupancy(model.l_max(), on).o, 1.0);
  EXPECT_EQ(cell_occupancy(model.l_max(), on).entropy, 0.0);
  EXPECT_EQ(cell_occupancy(-20.0f, on).o, 0.0);  // beyond the bounds
  EXPECT_EQ(cell_occupancy(20.0f, on).o, 1.0);
  // One update away from a bound is not clamped.
  const float above_min = model.l_min() - model.l_miss();
  EXPECT_NEAR(cell_occupancy(above_min, on).o, probability_from_log_odds(above_min), 1e-15);
  const float below_max = model.l_max() - model.l_hit();
  EXPECT_NEAR(cell_occupancy(below_max, on).entropy, binary_entropy_log_odds(below_max), 1e-15);
  // Switch off: the clamped probability and its 0.53 bits, as the plain formulas use.
  EXPECT_NEAR(cell_occupancy(model.l_min(), off).o, 0.1192, 1e-6);
  EXPECT_NEAR(cell_occupancy(model.l_min(), off).entropy, binary_entropy(0.1192), 1e-6);
  EXPECT_NEAR(cell_occupancy(model.l_min(), off).entropy, 0.528, 1e-3);
  EXPECT_NEAR(cell_occupancy(model.l_max(), off).o, 0.971, 1e-6);
}

TEST(ClampedCells, ClampedFreeRaysScoreFarBelowUnknownRays) {
  // Ten misses clamp every cell at p_min (OctoMap needs five).
  const GridGeometry g = geometry();
  const OccupancyGrid unknown = missed(g, 0), clamped = missed(g, 10);
  ASSERT_EQ(clamped.log_odds(0), OccupancyModel().l_min());
  const Eigen::Isometry3d pose = camera_pose_from_yaw(g.center(CellIndex(5, 15, 5)), 0.0);
  for (const char* name : kAllObjectives) {
    const auto obj = make_test_objective(name, g);
    const double u = obj->score(unknown, pose), c = obj->score(clamped, pose);
    EXPECT_GT(u, 1.0) << name;
    EXPECT_LT(c, 1e-3 * u) << name << ": clamped " << c << " unknown " << u;
    EXPECT_GE(c, 0.0) << name;
  }
}

TEST(ClampedCells, SwitchOffKeepsThePlainFormula) {
  // With the switch off a clamped cell is scored at its probability 0.1192: the
  // same values as a map whose bounds lie elsewhere, and CSQMI and I_UA then
  // prefer the clamped free rays to unknown ones (the reason for the decision).
  const GridGeometry g = geometry();
  const OccupancyGrid unknown = missed(g, 0), clamped = missed(g, 10);
  const Eigen::Isometry3d pose = camera_pose_from_yaw(g.center(CellIndex(5, 15, 5)), 0.0);
  ObjectiveParams off;
  off.clamped_cells_certain = false;
  // The same log-odds on a map whose model clamps elsewhere: nothing is at its bounds.
  OccupancyModel wide;
  wide.p_min = 0.01;
  wide.p_max = 0.999;
  OccupancyGrid elsewhere(g, wide);
  for (int64_t i = 0; i < clamped.num_cells(); ++i) {
    elsewhere.set_log_odds(i, clamped.log_odds(i));
    elsewhere.set_roi(i, clamped.roi(i));
  }
  for (const char* name : kAllObjectives) {
    EXPECT_EQ(make_test_objective(name, g, off)->score(clamped, pose), make_test_objective(name, g)->score(elsewhere, pose)) << name;
  }
  EXPECT_GT(make_test_objective("csqmi", g, off)->score(clamped, pose), make_test_objective("csqmi", g, off)->score(unknown, pose));
  const RayPattern rays = viewpoint_ray_pattern(off, DepthCamera::D455(5.0, 2), g);
  EXPECT_GT(evaluate_viewpoint(clamped, pose, rays, off).oavi.uncertainty,
            evaluate_viewpoint(unknown, pose, rays, off).oavi.uncertainty);
  EXPECT_EQ(evaluate_viewpoint(clamped, pose, rays, ObjectiveParams{}).oavi.uncertainty, 0.0);
}

// Reference: every cell of every ray through the plain per-beam formulas, no
// truncation, no memo.
ViewpointEvaluation reference(const OccupancyGrid& m, const Eigen::Isometry3d& pose, const RayPattern& rays,
                              const ObjectiveParams& p) {
  const ClampRule rule = ClampRule::from(p, m.model());
  std::vector<RayCell> cells(RayCaster::max_ray_cells(m.geometry(), p.max_range));
  const RayCaster caster(m.geometry(), pose.translation());
  CsqmiScratch s;
  ViewpointEvaluation ev;
  for (const Eigen::Vector3d& d : rays.directions) {
    const size_t n = caster.cast(pose.linear() * d, p.max_range, cells.data());
    std::vector<double> o, mu, o_roi, mu_roi;
    std::vector<OaviCell> oavi;
    for (size_t i = 0; i < n; ++i) {
      const int64_t idx = cells[i].index;
      CellOccupancy c{0.5, 1.0};
      if (m.observed(idx)) c = cell_occupancy(m.log_odds(idx), rule);
      o.push_back(c.o);
      mu.push_back(cells[i].mu);
      if (m.roi(idx)) {
        o_roi.push_back(c.o);
        mu_roi.push_back(cells[i].mu);
      }
      oavi.push_back({c.o, c.entropy, m.roi(idx), m.observed(idx), double(m.distance(idx))});
    }
    ev.csqmi += beam_csqmi(o, mu, p.max_range, p.range_sigma, p.csqmi_band_sigmas, s);
    ev.roi_csqmi += beam_csqmi(o_roi, mu_roi, p.max_range, p.range_sigma, p.csqmi_band_sigmas, s);
    ev.oavi += beam_oavi(oavi, p.alpha_roi, p.alpha_pa, p.max_range);
  }
  return ev;
}

TEST(ClampedCells, TruncationAtCertainOccupiedCellsIsExact) {
  // Random maps with many cells at both bounds; half the cells in the ROI.
  const GridGeometry g = geometry();
  const OccupancyModel model;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  OccupancyGrid m(g);
  for (int64_t i = 0; i < m.num_cells(); ++i) {
    const double r = u(rng);
    if (r < 0.05) m.set_log_odds(i, model.l_max());
    else if (r < 0.3) m.set_log_odds(i, model.l_min());
    else if (r < 0.6) m.set_log_odds(i, float(5 * u(rng) - 2.5));
    if (u(rng) < 0.5) m.set_roi(i, true);
    if (u(rng) < 0.3) m.lower_distance(i, float(6 * u(rng)));
  }
  const ObjectiveParams p;
  const RayPattern rays = viewpoint_ray_pattern(p, DepthCamera::D455(5.0, 2), g);
  for (double yaw : {0.0, 1.3, 2.9, -1.7}) {
    const Eigen::Isometry3d pose = camera_pose_from_yaw(g.center(CellIndex(14, 15, 5)), yaw);
    const ViewpointEvaluation ref = reference(m, pose, rays, p);
    const ViewpointEvaluation ev = evaluate_viewpoint(m, pose, rays, p);
    EXPECT_GT(ref.csqmi, 0.0);
    EXPECT_NEAR(ev.csqmi, ref.csqmi, 1e-9 * ref.csqmi) << yaw;
    EXPECT_NEAR(ev.roi_csqmi, ref.roi_csqmi, 1e-9 * ref.roi_csqmi) << yaw;
    EXPECT_NEAR(ev.oavi.oavi, ref.oavi.oavi, 1e-12 * ref.oavi.oavi) << yaw;
    EXPECT_NEAR(ev.oavi.uncertainty, ref.oavi.uncertainty, 1e-12 * ref.oavi.uncertainty) << yaw;
    EXPECT_NEAR(ev.oavi.roi, ref.oavi.roi, 1e-9) << yaw;
    EXPECT_NEAR(ev.oavi.proximity, ref.oavi.proximity, 1e-9) << yaw;
    EXPECT_NEAR(make_test_objective("csqmi", g)->score(m, pose), ref.csqmi, 1e-9 * ref.csqmi);
    EXPECT_NEAR(make_test_objective("roi_csqmi", g)->score(m, pose), ref.roi_csqmi, 1e-9 * ref.roi_csqmi);
    EXPECT_NEAR(make_test_objective("oavi", g)->score(m, pose), ref.oavi.oavi, 1e-12 * ref.oavi.oavi);
  }
}

}  // namespace
}  // namespace coexplore
