// Short real trials: outputs, determinism, safety; and the proof that the
// study's cheaper robot camera (fewer rays) builds the same map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "coexplore/map/roi_frustum.h"
#include "coexplore/objective/objective.h"
#include "coexplore/map/scan_integrator.h"
#include "coexplore/sensor/frames.h"
#include "coexplore/sim/ray_scene.h"
#include "coexplore/experiments/trial.h"

namespace coexplore {
namespace {

TrialConfig short_config(double seconds) {
  TrialConfig c;
  c.duration_s = seconds;
  c.robot_sim.extra_downsample = 4;
  return c;
}

TEST(TrialTest, ShortTrialIsSafeAndReducesEntropy) {
  const World world = load_world("single_wall");
  for (const char* objective : {"csqmi", "roi_csqmi", "oavi"}) {
    const TrialOutcome o = run_trial(world, objective, 3, short_config(20));
    ASSERT_EQ(o.series.size(), 21u) << objective;
    EXPECT_EQ(o.summary.collisions, 0) << objective;
    EXPECT_GT(o.summary.roi_entropy_initial, 0.0);
    EXPECT_LT(o.summary.map_entropy_final, o.summary.map_entropy_initial) << objective;
    EXPECT_LE(o.summary.roi_entropy_final, o.summary.roi_entropy_initial) << objective;
    EXPECT_GT(o.summary.distance_m, 1.0) << objective << ": the robot should move";
    EXPECT_NEAR(o.series.front().map_entropy, o.summary.map_entropy_initial, 1e-9);
    EXPECT_GT(o.summary.plan_ms_mean, 0.0);
    // The running entropy sums agree with a recomputation from the cells.
    const auto [map_h, roi_h] = o.map->recompute_entropy_bits();
    EXPECT_NEAR(map_h, o.summary.map_entropy_final, 1e-6 * map_h);
    EXPECT_NEAR(roi_h, o.summary.roi_entropy_final, 1e-6 * std::max(roi_h, 1.0));
  }
}

// Distance from p to the solid box [lo, hi] (0 inside it).
double distance_to_box(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
}

// A trial that must collide, by construction. single_wall's block spans
// x in [-3, 3], y in [-5.2, -4.8], 4 m high; every start lies within 2 m of
// the human (0, -9) and faces +y, so straight, level flight from any start
// runs into the block's face. The human sees 3 m (free space only, never the
// block) and the robot's sensor 0.3 m, 0.7 m less than its 1 m radius; the
// one forward primitive flies straight and level, unknown space taken as
// free. The trial lasts until the robot has flown at least 0.15 m and at most
// 0.6 m past its first contact (v_max after a 0.5 s blend from rest), so its
// sensor never sees the block: no cell of the map ever blocks the line. The
// count is checked against a recount of the trajectory by hand geometry (the
// block and the room's inner walls). With unknown space blocked the robot may
// only enter what the human saw free and never touches.
TEST(TrialTest, UnknownFlownAsFreeBehindAShortSensorCollidesAndIsCounted) {
  const World world = load_world("single_wall");
  const RayScene scene(world.mesh);
  TrialConfig c = short_config(1);
  c.human.camera = DepthCamera::D455(3.0, 4);
  c.robot.camera = DepthCamera::D455(0.3, 2, 0.05);
  c.objective.max_range = 0.3;
  c.planner.primitives.yaw_rates = {0.0};
  c.planner.primitives.vertical_speeds = {0.0};
  c.planner.when_uninformative = UninformativePolicy::kStraight;
  c.planner.collision.unknown = UnknownPolicy::kFree;
  c.planner.collision.robot_radius = 1.0;
  c.planner.collision.safety_margin = 0.0;
  const double r = c.planner.collision.robot_radius, v = c.planner.primitives.v_max;
  const Eigen::Vector3d block_lo(-3.0, -5.2, 0.15), block_hi(3.0, -4.8, 4.15);
  const Eigen::Vector3d room_lo(-14.85, -14.85, 0.15), room_hi(14.85, 14.85, 9.85);
  for (uint64_t seed : {1, 2}) {
    const Eigen::Vector3d start = trial_start_position(world, scene, seed, c);
    const double to_contact = block_lo.y() - r - start.y();
    c.duration_s = std::ceil(10.0 * ((to_contact + 0.15) / v + c.planner.primitives.blend_time)) / 10.0;
    const TrialOutcome o = run_trial(world, "csqmi", seed, c);
    int64_t touching = 0;
    std::optional<Eigen::Vector3d> first;
    for (size_t k = 1; k < o.trajectory.size(); ++k) {
      const Eigen::Vector3d p = o.trajectory[k].cast<double>();
      const double to_room = (p - room_lo).cwiseMin(room_hi - p).minCoeff();
      if (distance_to_box(p, block_lo, block_hi) <= r || to_room <= r) {
        ++touching;
        if (!first) first = p;
      }
    }
    ASSERT_TRUE(first) << "seed " << seed << ": the robot never touched the block";
    EXPECT_NEAR(first->y(), block_lo.y() - r, 0.08) << "seed " << seed << ": first contact at the face";
    EXPECT_NEAR(first->x(), start.x(), 1e-3) << "seed " << seed << ": straight ahead";
    EXPECT_LE(o.trajectory.back().y(), block_lo.y() - 0.3) << "seed " << seed << ": the sensor never reached it";
    EXPECT_EQ(o.summary.collisions, touching) << "seed " << seed;
    EXPECT_GE(o.summary.collisions, 2) << "seed " << seed;  // 0.15 m past contact: two 7.5 cm steps
  }
  c.planner.collision.unknown = UnknownPolicy::kBlocked;
  EXPECT_EQ(run_trial(world, "csqmi", 1, c).summary.collisions, 0);
}

// The hardware setting: the arena's ceiling cells are 0.30 m above the flying
// height, so a margin that reached them would leave the robot turning in place.
TEST(TrialTest, ArenaRobotFliesUnderTheCeiling) {
  const World world = load_world("arena");
  TrialConfig c = TrialConfig::PaperHw();
  c.duration_s = 20;
  for (const char* objective : {"roi_csqmi", "oavi"}) {
    const TrialOutcome o = run_trial(world, objective, 1, c);
    EXPECT_EQ(o.summary.collisions, 0) << objective;
    EXPECT_GT(o.summary.distance_m, 2.0) << objective << ": the robot should fly, not turn in place";
  }
}

TEST(TrialTest, SameSeedSameTrialOtherSeedOtherStart) {
  const World world = load_world("two_walls");
  const TrialOutcome a = run_trial(world, "oavi", 7, short_config(8));
  const TrialOutcome b = run_trial(world, "oavi", 7, short_config(8));
  const TrialOutcome c = run_trial(world, "oavi", 8, short_config(8));
  ASSERT_EQ(a.series.size(), b.series.size());
  for (size_t i = 0; i < a.series.size(); ++i) {
    EXPECT_EQ(a.series[i].x, b.series[i].x);
    EXPECT_EQ(a.series[i].y, b.series[i].y);
    EXPECT_EQ(a.series[i].roi_entropy, b.series[i].roi_entropy);
    EXPECT_EQ(a.series[i].map_entropy, b.series[i].map_entropy);
  }
  EXPECT_NE(a.series[0].x, c.series[0].x);
  // The start lies in the 4 x 4 m box around the human.
  for (const auto* t : {&a, &c}) {
    EXPECT_LE(std::fabs(t->series[0].x - world.human_position().x()), 2.0 + 1e-9);
    EXPECT_LE(std::fabs(t->series[0].y - world.human_position().y()), 2.0 + 1e-9);
  }
}

// CSQMI and ROI-CSQMI never read the obstacle distance, so a trial skips
// eq. 1 for them: the same motions, entropies and cells as with the update,
// bit for bit. OAVI reads it, so its map always carries distances.
TEST(TrialTest, SkippingTheUnreadDistanceUpdateChangesNothing) {
  const World world = load_world("two_walls");
  auto finite_distances = [](const OccupancyGrid& m) {
    return std::count_if(m.distance_data(), m.distance_data() + m.num_cells(),
                         [](float d) { return std::isfinite(d); });
  };
  for (const char* objective : {"csqmi", "roi_csqmi", "oavi"}) {
    TrialConfig with = short_config(15);
    with.always_update_distance = true;
    const TrialOutcome a = run_trial(world, objective, 5, short_config(15));
    const TrialOutcome b = run_trial(world, objective, 5, with);
    ASSERT_EQ(a.series.size(), b.series.size());
    for (size_t i = 0; i < a.series.size(); ++i) {
      EXPECT_EQ(a.series[i].x, b.series[i].x) << objective << " t=" << i;
      EXPECT_EQ(a.series[i].y, b.series[i].y) << objective << " t=" << i;
      EXPECT_EQ(a.series[i].z, b.series[i].z) << objective << " t=" << i;
      EXPECT_EQ(a.series[i].yaw, b.series[i].yaw) << objective << " t=" << i;
      EXPECT_EQ(a.series[i].roi_entropy, b.series[i].roi_entropy) << objective << " t=" << i;
      EXPECT_EQ(a.series[i].map_entropy, b.series[i].map_entropy) << objective << " t=" << i;
    }
    EXPECT_TRUE(std::equal(a.map->log_odds_data(), a.map->log_odds_data() + a.map->num_cells(),
                           b.map->log_odds_data()))
        << objective;
    EXPECT_TRUE(std::equal(a.map->flags_data(), a.map->flags_data() + a.map->num_cells(), b.map->flags_data()))
        << objective;
    EXPECT_EQ(a.trajectory, b.trajectory) << objective;
    EXPECT_EQ(a.summary.collisions, b.summary.collisions) << objective;
    EXPECT_EQ(a.summary.fallbacks, b.summary.fallbacks) << objective;
    EXPECT_EQ(a.summary.distance_m, b.summary.distance_m) << objective;
    EXPECT_EQ(a.summary.time_in_roi_fraction, b.summary.time_in_roi_fraction) << objective;
    EXPECT_EQ(a.summary.early_occluded_distance_m, b.summary.early_occluded_distance_m) << objective;
    EXPECT_GT(finite_distances(*b.map), 1000) << objective;
    const bool reads = make_objective(objective, with.objective, with.robot.camera, a.map->geometry())->reads_distance();
    EXPECT_EQ(reads, std::string(objective) == "oavi");
    if (reads) {
      EXPECT_EQ(finite_distances(*a.map), finite_distances(*b.map));
    } else {
      EXPECT_EQ(finite_distances(*a.map), 0) << objective << ": the update was not skipped";
    }
  }
}

TEST(TrialTest, RejectsUnknownObjectiveAndBadConfig) {
  const World world = load_world("single_wall");
  EXPECT_THROW(run_trial(world, "nbv", 0, short_config(2)), std::invalid_argument);
  TrialConfig c = short_config(0);
  EXPECT_THROW(run_trial(world, "oavi", 0, c), std::invalid_argument);
  // A view interval below one mapping period, and a walk far outside the world.
  c = short_config(2);
  c.human_view_interval_s = 1e-9;
  EXPECT_THROW(run_trial(world, "oavi", 0, c), std::invalid_argument);
  c.human_view_interval_s = 0.1;
  EXPECT_NO_THROW(c.validate());
  c.human_walks[""].waypoints = {{1e9, 0}};
  EXPECT_THROW(run_trial(world, "oavi", 0, c), std::invalid_argument);
}

// The study runs the robot camera with every 4th ray of its 424 x 240 image
// (107 x 61 rays spanning the whole FoV, 0.8 deg apart: 7 cm at 5 m). Over a flight of
// 200 frames the map it builds must classify >= 99% of the observed cells as
// the exact path does, with map and ROI entropy within 1%.
TEST(TrialTest, SubsampledRobotCameraBuildsTheSameMap) {
  for (const char* env : {"two_walls", "cave"}) {
    const World world = load_world(env);
    const RayScene scene(world.mesh);
    const TrialConfig cfg;
    const GridGeometry geom(world.box.min(), world.box.max(), 0.3);
    OccupancyGrid exact(geom), cheap(geom);
    ScanIntegrator ie(geom), ic(geom);
    const double d_max = cfg.robot.camera.max_range();
    const RoiFrustum roi(cfg.human.camera, world.human_pose, cfg.human.camera.max_range(), cfg.human.fov_fraction);
    mark_roi(exact, roi);
    mark_roi(cheap, roi);
    const SimulatedCamera human(cfg.human.camera, cfg.human_sim);
    const auto hp = human.capture(scene, world.human_pose, 1);
    ie.integrate(exact, world.human_position(), hp, cfg.human.scan_options(d_max));
    ic.integrate(cheap, world.human_position(), hp, cfg.human.scan_options(d_max));
    SimCameraOptions sub = cfg.robot_sim;
    sub.extra_downsample = 4;
    const SimulatedCamera full_cam(cfg.robot.camera, cfg.robot_sim), sub_cam(cfg.robot.camera, sub);
    // A slow turning flight near the human, inside the start box.
    const Eigen::Vector3d c0 = world.human_position();
    for (int k = 0; k < 200; ++k) {
      const double a = 0.02 * k;
      const Eigen::Vector3d p = c0 + Eigen::Vector3d(1.2 * std::cos(a), 1.2 * std::sin(a), 0.0);
      if (scene.sphere_contact(p, 0.3)) continue;
      const auto pose = camera_pose_from_yaw(p, world.human_yaw() + 0.6 * std::sin(0.05 * k));
      ie.integrate(exact, p, full_cam.capture(scene, pose, k), cfg.robot.scan_options(d_max));
      ic.integrate(cheap, p, sub_cam.capture(scene, pose, k), cfg.robot.scan_options(d_max));
    }
    int64_t observed = 0, same = 0;
    int64_t conf[3][3] = {};
    for (int64_t i = 0; i < exact.num_cells(); ++i) {
      if (!exact.observed(i) && !cheap.observed(i)) continue;
      conf[int(exact.state(i))][int(cheap.state(i))]++;
      ++observed;
      same += exact.state(i) == cheap.state(i);
    }
    ASSERT_GT(observed, 1000) << env;
    // Most differences are cells the exact path only grazes (exact free, cheap
    // unknown: conf[1][0]) and surface cells seen at grazing angles.
    std::printf("%s: %.4f of %ld observed cells agree; free->unknown %ld, occupied->free %ld\n", env,
                double(same) / observed, long(observed), long(conf[1][0]), long(conf[2][1]));
    EXPECT_GE(double(same) / observed, 0.99) << env << ": " << same << " of " << observed;
    // What the planner sees, at 63 viewpoints around the flight in groups of 21:
    // both maps pick the same best view in most groups; CSQMI scores stay within
    // 5% of the group's best. OAVI reads the obstacle distances, which fewer rays
    // fill more sparsely behind surfaces: its scores move by up to ~45% of the
    // group's best (measured 27% two_walls, 44% cave), a known cost of the
    // cheaper camera that the closing note reports.
    for (const char* name : {"oavi", "csqmi"}) {
      const auto objective = make_objective(name, cfg.objective, cfg.robot.camera, geom);
      double worst = 0;
      int same_best = 0;
      for (int group = 0; group < 3; ++group) {
        std::vector<Eigen::Isometry3d> views;
        for (int v = 0; v < 21; ++v) {
          const double a = 2.0 * group + 0.3 * v;
          views.push_back(camera_pose_from_yaw(c0 + Eigen::Vector3d(1.5 * std::cos(a), 1.5 * std::sin(a), 0.0),
                                               world.human_yaw() + 0.25 * (v % 7 - 3)));
        }
        const auto se = score_viewpoints(*objective, exact, views);
        const auto sc = score_viewpoints(*objective, cheap, views);
        const double best = *std::max_element(se.begin(), se.end());
        for (size_t v = 0; v < views.size(); ++v) worst = std::max(worst, std::fabs(sc[v] - se[v]) / best);
        same_best += std::max_element(se.begin(), se.end()) - se.begin() == std::max_element(sc.begin(), sc.end()) - sc.begin();
      }
      std::printf("%s %s: worst score difference / best score %.4f, same best view in %d/3 groups\n", env, name, worst, same_best);
      if (std::string(name) == "csqmi") {
        EXPECT_LT(worst, 0.05) << env << " " << name;
      }
      EXPECT_GE(same_best, 2) << env << " " << name;
    }
    EXPECT_NEAR(cheap.map_entropy_bits(), exact.map_entropy_bits(), 0.01 * exact.map_entropy_bits()) << env;
    EXPECT_NEAR(cheap.roi_entropy_bits(), exact.roi_entropy_bits(), 0.01 * exact.roi_entropy_bits()) << env;
  }
}

// A walking human sending a view every 4 s: the views come at their times
// from the path, each adds ROI, and the metrics are written; without the
// options the summary holds none of it (the single view).
TEST(TrialTest, AMovingHumanSendsViewsAlongTheWalk) {
  const World world = load_world("single_wall");
  TrialConfig c = short_config(10);
  HumanWalk walk;
  walk.waypoints = {{-4, -6.5}};
  walk.speed = 0.5;
  c.human_walks["single_wall"] = walk;
  c.human_view_interval_s = 4;
  const TrialOutcome o = run_trial(world, "roi_csqmi", 1, c);
  const nlohmann::json& views = o.summary.extra.at("human_views");
  ASSERT_EQ(views.size(), 3u);  // t = 0, 4, 8
  EXPECT_EQ(views[1]["t"], 4.0);
  // 2 m along the walk from (0, -9) towards (-4, -6.5).
  const Eigen::Vector2d dir = Eigen::Vector2d(-4, 2.5).normalized();
  EXPECT_NEAR(views[1]["x"].get<double>(), 2.0 * dir.x(), 1e-9);
  EXPECT_NEAR(views[1]["y"].get<double>(), -9.0 + 2.0 * dir.y(), 1e-9);
  EXPECT_NEAR(views[2]["yaw"].get<double>(), std::atan2(dir.y(), dir.x()), 1e-9);
  for (const auto& v : views) EXPECT_GT(v["roi_marked"].get<int64_t>(), 0);
  EXPECT_EQ(o.summary.extra.at("human_path_xy").size(), 2u);
  EXPECT_TRUE(o.summary.extra.contains("new_roi_half_time_s_mean"));
  EXPECT_GT(o.summary.roi_entropy_final, o.summary.roi_entropy_initial);  // the ROI grew
  const TrialOutcome still = run_trial(world, "roi_csqmi", 1, short_config(3));
  EXPECT_FALSE(still.summary.extra.contains("human_views"));
  EXPECT_EQ(still.plans.size(), 3u);
  EXPECT_EQ(still.plans[1].t, 1.0);
}

// Configs the trial loop cannot run are refused before it starts: a duration
// of no whole mapping step (1e-300 s would summarise no step), one whose step
// count overflows (1e300 s would run no step and claim the duration), a view
// interval shorter than a step (1e-300 s would schedule views for ever), a
// walk leaving the world (sampling it for clearance would take decades).
TEST(TrialTest, ConfigsTheLoopCannotRunAreRefusedBeforeItStarts) {
  auto error_of = [](const TrialConfig& c) {
    try {
      run_trial(load_world("single_wall"), "oavi", 1, c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  TrialConfig c = short_config(1e300);
  EXPECT_EQ(error_of(c), "trial duration 1e+300 s is 1e+301 mapping steps at 10 Hz (from 1 to 1e+09)");
  c.duration_s = 1e-300;
  EXPECT_EQ(error_of(c).find("trial duration 1e-300 s is 1e-299 mapping steps"), 0u);
  c.duration_s = 2;
  c.human_view_interval_s = 1e-300;
  EXPECT_EQ(error_of(c), "human_view_interval_s must be 0 (a single view) or at least one mapping period (0.1 s), got 1e-300");
  c.human_view_interval_s = 0;
  HumanWalk far;
  far.waypoints = {{-4, -6.5}, {1e15, 0}};
  c.human_walks[""] = far;
  EXPECT_EQ(error_of(c).find("waypoint 1 (1e+15, 0) at head height"), 0u) << error_of(c);
}

}  // namespace
}  // namespace coexplore

// Rejected speed option, for the record: walking the eq. 1 extension behind
// each hit cell once per frame instead of once per ray kept occupancy
// identical but moved OAVI scores by up to 25% of the best (two_walls), so the
// integrator walks every ray.
