// Viewpoint-level properties shared by all objectives, the ray patterns, the
// factory and thread-count independence of score_viewpoints.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <map>
#include <random>

#include "coexplore/map/ray_caster.h"
#include "coexplore/map/test/ray_reference.h"
#include "coexplore/objective/evaluate.h"
#include "coexplore/objective/objective.h"
#include "coexplore/objective/test/test_objectives.h"
#include "coexplore/base/simd.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

using testing::kAllObjectives;
using testing::make_test_objective;

GridGeometry small_geometry() { return GridGeometry({0, 0, 0}, {9, 9, 3}, 0.3); }

OccupancyGrid filled(const GridGeometry& g, bool known_free, bool roi) {
  OccupancyGrid m(g);
  for (int64_t i = 0; i < m.num_cells(); ++i) {
    if (known_free) m.set_log_odds(i, -6.9f);  // o = 0.001: fully known
    if (roi) m.set_roi(i, true);
  }
  return m;
}

TEST(RayPattern, CameraGridCoversTheFieldOfView) {
  const DepthCamera cam = DepthCamera::D455(5.0, 2);
  const RayPattern r = camera_ray_pattern(cam.hfov(), cam.vfov(), 0.3 / 5.0);
  EXPECT_EQ(r.directions.size(), size_t(26 * 17));
  EXPECT_FALSE(r.world_frame);
  for (const auto& d : r.directions) {
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    EXPECT_LE(std::fabs(d.x() / d.z()), std::tan(0.5 * cam.hfov()) + 1e-12);
    EXPECT_LE(std::fabs(d.y() / d.z()), std::tan(0.5 * cam.vfov()) + 1e-12);
  }
  EXPECT_THROW(camera_ray_pattern(cam.hfov(), cam.vfov(), 0.0), std::invalid_argument);
}

TEST(RayPattern, PlanarFanIsOmnidirectionalInThePlane) {
  const RayPattern r = planar_fan_pattern(8);
  ASSERT_EQ(r.directions.size(), 8u);
  EXPECT_TRUE(r.world_frame);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& d : r.directions) {
    EXPECT_EQ(d.z(), 0.0);
    sum += d;
  }
  EXPECT_LT(sum.norm(), 1e-12);
  ObjectiveParams p;
  p.max_range = 3.0;
  EXPECT_EQ(p.resolved_planar_beams(0.1), 189);  // ceil(2 pi * 3 / 0.1)
}

TEST(CastRay, MidpointDistancesAndOriginCellExcluded) {
  const GridGeometry g = small_geometry();
  const Eigen::Vector3d origin = g.center(CellIndex(2, 5, 5));
  std::vector<RayCell> cells;
  testing::cast_ray(g, origin, Eigen::Vector3d::UnitX(), 1.0, cells);
  // Cells 3, 4 fully (mu = 0.3, 0.6); cell 5 from 0.75 to max range 1.0 (mu 0.875).
  ASSERT_EQ(cells.size(), 3u);
  const double expected_mu[] = {0.3, 0.6, 0.875};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(cells[k].index, g.linear(CellIndex(3 + k, 5, 5)));
    EXPECT_NEAR(cells[k].mu, expected_mu[k], 1e-12);
  }
  // Stops at the map boundary.
  cells.clear();
  testing::cast_ray(g, origin, -Eigen::Vector3d::UnitX(), 5.0, cells);
  EXPECT_EQ(cells.size(), 2u);
}

TEST(CastRay, FastCasterMatchesTheReferenceTraversal) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const GridGeometry& g : {small_geometry(), GridGeometry::Planar({0, 0}, {4, 4}, 0.1)}) {
    std::vector<RayCell> fast(RayCaster::max_ray_cells(g, 4.0));
    for (int k = 0; k < 300; ++k) {
      Eigen::Vector3d o(g.min() + (g.max() - g.min()).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))));
      Eigen::Vector3d d(2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1);
      if (g.is_planar()) {
        o.z() = 0.05;
        d.z() = 0;
      }
      d.normalize();
      const double range = 0.05 + 3.5 * u(rng);
      std::vector<RayCell> ref;
      testing::cast_ray(g, o, d, range, ref);
      const size_t n = RayCaster(g, o).cast(d, range, fast.data());
      ASSERT_EQ(n, ref.size()) << k;
      for (size_t i = 0; i < n; ++i) {
        EXPECT_EQ(fast[i].index, ref[i].index) << k << " " << i;
        EXPECT_NEAR(fast[i].mu, ref[i].mu, 1e-9) << k << " " << i;
      }
    }
  }
}

TEST(CastRay, PairedCastIsBitForBitTwoSingleCasts) {
  // cast2 steps two rays on SSE2 lanes until both end: same cells, same mu bits,
  // whichever ray is longer, for rays ending inside the origin's cell too.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const GridGeometry& g : {small_geometry(), GridGeometry::Planar({0, 0}, {4, 4}, 0.1)}) {
    const size_t cap = RayCaster::max_ray_cells(g, 4.0);
    std::vector<RayCell> a(cap), b(cap), ref_a(cap), ref_b(cap);
    for (int k = 0; k < 500; ++k) {
      Eigen::Vector3d o(g.min() + (g.max() - g.min()).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))));
      if (g.is_planar()) o.z() = 0.05;
      auto random_dir = [&] {
        Eigen::Vector3d d(2 * u(rng) - 1, 2 * u(rng) - 1, g.is_planar() ? 0.0 : 2 * u(rng) - 1);
        if (k % 7 == 0) d.x() = 0.0;  // axis-parallel components
        if (d.norm() < 1e-3) d = Eigen::Vector3d::UnitY();
        return Eigen::Vector3d(d.normalized());
      };
      const Eigen::Vector3d d0 = random_dir(), d1 = random_dir();
      const double range = k % 5 == 0 ? 0.01 * u(rng) : 0.05 + 3.9 * u(rng);
      const RayCaster caster(g, o);
      size_t n0 = 0, n1 = 0;
      caster.cast2(d0, d1, range, a.data(), b.data(), n0, n1);
      const size_t r0 = caster.cast(d0, range, ref_a.data()), r1 = caster.cast(d1, range, ref_b.data());
      ASSERT_EQ(n0, r0) << k;
      ASSERT_EQ(n1, r1) << k;
      for (size_t i = 0; i < n0; ++i) {
        EXPECT_EQ(a[i].index, ref_a[i].index) << k << " " << i;
        EXPECT_EQ(a[i].mu, ref_a[i].mu) << k << " " << i;
      }
      for (size_t i = 0; i < n1; ++i) {
        EXPECT_EQ(b[i].index, ref_b[i].index) << k << " " << i;
        EXPECT_EQ(b[i].mu, ref_b[i].mu) << k << " " << i;
      }
    }
  }
}

TEST(CastRay, FourLaneCastIsBitForBitFourSingleCasts) {
  // cast4 steps four rays on AVX2 lanes (or two pairs of lanes): same cells and
  // mu bits as cast() for each, when the four end at different steps and when
  // some end inside the origin's cell; both builds.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const bool default_avx2 = simd::use_avx2();
  int checked = 0;
  for (bool avx2 : {true, false}) {
    simd::set_avx2(avx2);
    for (const GridGeometry& g : {small_geometry(), GridGeometry::Planar({0, 0}, {4, 4}, 0.1)}) {
      const size_t cap = RayCaster::max_ray_cells(g, 4.0);
      std::vector<int64_t> index(4 * cap);
      std::vector<double> mu(4 * cap);
      std::vector<RayCell> ref(cap);
      for (int k = 0; k < 300; ++k) {
        Eigen::Vector3d o(g.min() + (g.max() - g.min()).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))));
        if (g.is_planar()) o.z() = 0.05;
        Eigen::Vector3d d[4];
        for (auto& dir : d) {
          dir = Eigen::Vector3d(2 * u(rng) - 1, 2 * u(rng) - 1, g.is_planar() ? 0.0 : 2 * u(rng) - 1);
          if (k % 7 == 0) dir.x() = 0.0;  // axis-parallel components
          if (dir.norm() < 1e-3) dir = Eigen::Vector3d::UnitY();
          dir.normalize();
        }
        const double range = k % 5 == 0 ? 0.01 * u(rng) : 0.05 + 3.9 * u(rng);
        const RayCaster caster(g, o);
        size_t count[4];
        caster.cast4(d, range, index.data(), mu.data(), count);
        for (size_t r = 0; r < 4; ++r) {
          const size_t n = caster.cast(d[r], range, ref.data());
          ASSERT_EQ(count[r], n) << k << " " << r;
          for (size_t i = 0; i < n; ++i) {
            EXPECT_EQ(index[4 * i + r], ref[i].index) << k << " " << r << " " << i;
            EXPECT_EQ(mu[4 * i + r], ref[i].mu) << k << " " << r << " " << i;
          }
          ++checked;
        }
      }
    }
  }
  simd::set_avx2(default_avx2);
  EXPECT_EQ(checked, 2 * 2 * 300 * 4);
}

TEST(Objectives, KnownCellsScoreFarBelowUnknownCells) {
  const GridGeometry g = small_geometry();
  const OccupancyGrid unknown = filled(g, false, true), known = filled(g, true, true);
  const Eigen::Isometry3d pose = camera_pose_from_yaw(g.center(CellIndex(5, 15, 5)), 0.0);
  for (const char* name : kAllObjectives) {
    const auto obj = make_test_objective(name, g);
    const double u = obj->score(unknown, pose), k = obj->score(known, pose);
    EXPECT_GT(u, 0.0) << name;
    EXPECT_LT(k, 0.2 * u) << name << ": known " << k << " unknown " << u;
  }
}

TEST(Objectives, ZeroLengthRaysScoreZero) {
  const GridGeometry g = small_geometry();
  const OccupancyGrid m = filled(g, false, true);
  ObjectiveParams p;
  p.max_range = 0.1;  // never leaves the sensor's own cell (centre to face: 0.15 m)
  p.ray_spacing = 0.1;
  const Eigen::Isometry3d pose = camera_pose_from_yaw(g.center(CellIndex(5, 15, 5)), 0.3);
  for (const char* name : kAllObjectives) EXPECT_EQ(make_test_objective(name, g, p)->score(m, pose), 0.0) << name;
}

TEST(Objectives, RoiCsqmiEqualsCsqmiWhenAllRoiAndZeroWhenNone) {
  const GridGeometry g = small_geometry();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(-2.0f, 3.5f);
  OccupancyGrid all(g), none(g);
  for (int64_t i = 0; i < all.num_cells(); ++i) {
    if (i % 3 != 0) {  // a third unknown, the rest random log-odds
      const float l = u(rng);
      all.set_log_odds(i, l);
      none.set_log_odds(i, l);
    }
    all.set_roi(i, true);
  }
  const auto csqmi = make_test_objective("csqmi", g), roi = make_test_objective("roi_csqmi", g);
  for (double yaw : {0.0, 1.0, 2.5, -2.0}) {
    const Eigen::Isometry3d pose = camera_pose_from_yaw(g.center(CellIndex(15, 15, 5)), yaw);
    EXPECT_EQ(roi->score(all, pose), csqmi->score(all, pose));
    EXPECT_EQ(roi->score(none, pose), 0.0);
    EXPECT_EQ(csqmi->score(all, pose), csqmi->score(none, pose));  // CSQMI ignores the ROI
  }
}

TEST(Objectives, ViewpointOutsideTheMapThrows) {
  const GridGeometry g = small_geometry();
  const OccupancyGrid m(g);
  for (const char* name : kAllObjectives) {
    const auto obj = make_test_objective(name, g);
    EXPECT_THROW(obj->score(m, camera_pose_from_yaw({-0.1, 1, 1}, 0)), std::invalid_argument);
    EXPECT_THROW(obj->score(m, camera_pose_from_yaw({1, 1, 3.0}, 0)), std::invalid_argument);
    const std::vector<Eigen::Isometry3d> vps{camera_pose_from_yaw({1, 1, 1}, 0),
                                             camera_pose_from_yaw({1, 10, 1}, 0)};
    try {
      score_viewpoints(*obj, m, vps);
      ADD_FAILURE() << "no throw";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("(1, 10, 1)"), std::string::npos) << e.what();
    }
  }
}

TEST(Objectives, FactoryRejectsUnknownNamesAndBadParams) {
  const GridGeometry g = small_geometry();
  try {
    make_test_objective("entropy", g);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'entropy'"), std::string::npos) << e.what();
  }
  ObjectiveParams p;
  p.alpha_roi = -0.1;
  EXPECT_THROW(make_test_objective("oavi", g, p), std::invalid_argument);
  for (const char* name : kAllObjectives) EXPECT_EQ(make_test_objective(name, g)->name(), name);
}

TEST(Objectives, PlanarMapUsesTheFan) {
  const GridGeometry g = GridGeometry::Planar({0, 0}, {3, 3}, 0.1);
  const OccupancyGrid m(g);
  ObjectiveParams p;
  p.max_range = 1.0;
  p.planar_beams = 16;
  const RayPattern r = viewpoint_ray_pattern(p, DepthCamera::D455(1.0, 2), g);
  EXPECT_EQ(r.directions.size(), 16u);
  Eigen::Isometry3d vp = Eigen::Isometry3d::Identity();
  vp.translation() = g.center(CellIndex(15, 15, 0));
  // Omnidirectional: the orientation does not matter.
  const auto obj = make_test_objective("oavi", g, p);
  Eigen::Isometry3d turned = camera_pose_from_yaw(vp.translation(), 0.7);
  EXPECT_EQ(obj->score(m, vp), obj->score(m, turned));
  EXPECT_GT(obj->score(m, vp), 0.0);
}

TEST(ScoreViewpoints, SameResultForOneAndManyThreads) {
  const GridGeometry g = GridGeometry({0, 0, 0}, {12, 12, 4}, 0.3);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  OccupancyGrid m(g);
  for (int64_t i = 0; i < m.num_cells(); ++i) {
    if (u(rng) < 0.4) m.set_log_odds(i, float(4 * u(rng) - 2));
    if (u(rng) < 0.5) m.set_roi(i, true);
    if (u(rng) < 0.3) m.lower_distance(i, float(6 * u(rng)));
  }
  std::vector<Eigen::Isometry3d> vps;
  for (int k = 0; k < 40; ++k) {
    vps.push_back(camera_pose_from_yaw({0.5 + 11 * u(rng), 0.5 + 11 * u(rng), 0.5 + 3 * u(rng)},
                                       6.28 * u(rng)));
  }
  for (const char* name : kAllObjectives) {
    const auto obj = make_test_objective(name, g);
    std::vector<double> one, many;
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      one = score_viewpoints(*obj, m, vps);
    }
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 8);
      many = score_viewpoints(*obj, m, vps);
    }
    ASSERT_EQ(one.size(), vps.size());
    for (size_t i = 0; i < vps.size(); ++i) {
      EXPECT_EQ(one[i], many[i]) << name << " " << i;
      EXPECT_EQ(one[i], obj->score(m, vps[i])) << name << " " << i;
    }
  }
}

TEST(Evaluate, MatchesTheSingleObjectives) {
  const GridGeometry g = small_geometry();
  OccupancyGrid m(g);
  for (int64_t i = 0; i < m.num_cells(); i += 2) m.set_roi(i, true);
  for (int64_t i = 0; i < m.num_cells(); i += 7) m.set_log_odds(i, 1.5f);
  ObjectiveParams p;
  const Eigen::Isometry3d pose = camera_pose_from_yaw(g.center(CellIndex(5, 15, 5)), 0.2);
  const ViewpointEvaluation ev =
      evaluate_viewpoint(m, pose, viewpoint_ray_pattern(p, DepthCamera::D455(5.0, 2), g), p);
  EXPECT_EQ(ev.csqmi, make_test_objective("csqmi", g)->score(m, pose));
  EXPECT_EQ(ev.roi_csqmi, make_test_objective("roi_csqmi", g)->score(m, pose));
  EXPECT_EQ(ev.oavi.oavi, make_test_objective("oavi", g)->score(m, pose));
  // The single traversal against the objectives' definitions, ray by ray: the
  // plain reference cast, each cell's o and H, the three-term CSQMI formula on
  // all cells (CSQMI) and on the ROI cells alone (ROI-CSQMI), and beam_oavi.
  const RayPattern rays = viewpoint_ray_pattern(p, DepthCamera::D455(5.0, 2), g);
  const ClampRule rule = ClampRule::from(p, m.model());
  double csqmi = 0, roi_csqmi = 0;
  OaviTerms oavi;
  CsqmiScratch scratch;
  for (const Eigen::Vector3d& d : rays.directions) {
    std::vector<RayCell> cells;
    testing::cast_ray(g, pose.translation(), pose.linear() * d, p.max_range, cells);
    std::vector<double> o, mu, roi_o, roi_mu;
    std::vector<OaviCell> oc;
    for (const RayCell& c : cells) {
      const bool seen = m.observed(c.index);
      const CellOccupancy occ = seen ? cell_occupancy(m.log_odds(c.index), rule) : CellOccupancy{0.5, 1.0};
      o.push_back(occ.o);
      mu.push_back(c.mu);
      if (m.roi(c.index)) {
        roi_o.push_back(occ.o);
        roi_mu.push_back(c.mu);
      }
      oc.push_back({occ.o, occ.entropy, m.roi(c.index), seen, double(m.distance_data()[c.index])});
    }
    csqmi += beam_csqmi(o, mu, p.max_range, p.range_sigma, p.csqmi_band_sigmas, scratch);
    roi_csqmi += beam_csqmi(roi_o, roi_mu, p.max_range, p.range_sigma, p.csqmi_band_sigmas, scratch);
    oavi += beam_oavi(oc, p.alpha_roi, p.alpha_pa, p.max_range);
  }
  EXPECT_GT(csqmi, 0.0);
  // CSQMI is not monotone in the cells it sums over, so only "the ROI filter acts" holds.
  EXPECT_NE(csqmi, roi_csqmi);
  EXPECT_GT(roi_csqmi, 0.0);
  EXPECT_NEAR(ev.csqmi, csqmi, 1e-9 * csqmi);
  EXPECT_NEAR(ev.roi_csqmi, roi_csqmi, 1e-9 * roi_csqmi);
  EXPECT_NEAR(ev.oavi.oavi, oavi.oavi, 1e-9 * oavi.oavi);
  EXPECT_NEAR(ev.oavi.uncertainty, oavi.uncertainty, 1e-9 * oavi.uncertainty);
  EXPECT_NEAR(ev.oavi.roi, oavi.roi, 1e-9 * oavi.roi);
  EXPECT_NEAR(ev.oavi.proximity, oavi.proximity, 1e-9 * oavi.proximity);
  EXPECT_GT(oavi.uncertainty, 0.0);
}

// oavi_sum: distinct_cells against its definition: every cell the viewpoint's
// rays touch once, with the largest H * P_V any ray gives it, its I_ROI and I_PA.
TEST(Evaluate, OaviOverDistinctCellsCountsEachCellOnceWithItsMostVisibleRay) {
  const GridGeometry g = small_geometry();
  OccupancyGrid m(g);
  for (int64_t i = 0; i < m.num_cells(); i += 3) m.set_roi(i, true);
  for (int64_t i = 0; i < m.num_cells(); i += 5) m.set_log_odds(i, -0.4f);
  for (int64_t i = 0; i < m.num_cells(); i += 11) m.set_log_odds(i, 0.85f);
  ObjectiveParams p;
  p.oavi_distinct_cells = true;
  const Eigen::Isometry3d pose = camera_pose_from_yaw(g.center(CellIndex(5, 15, 5)), 0.2);
  const RayPattern rays = viewpoint_ray_pattern(p, DepthCamera::D455(5.0, 2), g);
  const ViewpointEvaluation ev = evaluate_viewpoint(m, pose, rays, p);
  const ClampRule rule = ClampRule::from(p, m.model());
  std::map<int64_t, double> best_ua;
  std::map<int64_t, std::pair<double, double>> weights;
  for (const Eigen::Vector3d& d : rays.directions) {
    std::vector<RayCell> cells;
    testing::cast_ray(g, pose.translation(), pose.linear() * d, p.max_range, cells);
    double pv = 1.0;
    for (const RayCell& c : cells) {
      const bool seen = m.observed(c.index);
      const CellOccupancy occ = seen ? cell_occupancy(m.log_odds(c.index), rule) : CellOccupancy{0.5, 1.0};
      const double ua = occ.entropy * pv;
      pv *= 1.0 - occ.o;
      best_ua[c.index] = std::max(best_ua[c.index], ua);
      weights[c.index] = {oavi_roi_weight(m.roi(c.index), p.alpha_roi),
                          oavi_proximity_weight(seen, double(m.distance_data()[c.index]), p.max_range, p.alpha_pa)};
    }
  }
  OaviTerms want;
  for (const auto& [cell, ua] : best_ua) {
    want.uncertainty += ua;
    want.roi += weights[cell].first;
    want.proximity += weights[cell].second;
    want.oavi += ua * weights[cell].first * weights[cell].second;
  }
  EXPECT_NEAR(ev.oavi.oavi, want.oavi, 1e-9 * want.oavi);
  EXPECT_NEAR(ev.oavi.uncertainty, want.uncertainty, 1e-9 * want.uncertainty);
  EXPECT_NEAR(ev.oavi.roi, want.roi, 1e-9 * want.roi);
  EXPECT_NEAR(ev.oavi.proximity, want.proximity, 1e-9 * want.proximity);
  // Rays overlap near the origin, so the per-ray sum counts more.
  p.oavi_distinct_cells = false;
  const ViewpointEvaluation per_ray = evaluate_viewpoint(m, pose, rays, p);
  EXPECT_GT(per_ray.oavi.roi, 1.5 * ev.oavi.roi);
  // CSQMI does not change, and a second call gives the same bits (the marks are reset).
  p.oavi_distinct_cells = true;
  EXPECT_EQ(evaluate_viewpoint(m, pose, rays, p).oavi.oavi, ev.oavi.oavi);
  EXPECT_EQ(evaluate_viewpoint(m, pose, rays, p, {true, false, true}).csqmi,
            evaluate_viewpoint(m, pose, rays, p, {true, false, false}).csqmi);
}

}  // namespace
}  // namespace coexplore
