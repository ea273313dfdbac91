#include "coexplore/ros/lockstep_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "coexplore/experiments/trial.h"
#include "coexplore/ros/conversions.h"
#include "coexplore/ros/test/ros_test_util.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

using namespace coexplore::ros1;

// What a frame becomes after the trip through the messages: the image and
// camera info the simulator node publishes, decoded as coexplore_node does.
DepthFrame through_messages(const DepthFrame& f, const DepthCamera& configured) {
  sensor_msgs::Image image = image_from_depth(f.depth);
  sensor_msgs::CameraInfo info = info_from_camera(f.camera);
  image.header.stamp = info.header.stamp = stamp(f.t);
  return frame_from_messages(image, info, isometry(transform(f.world_from_camera)), configured, 0.001);
}

// The nodes' loop in one process, with no master: the simulator's frames and
// odometry and the plans go through the message conversions, in lockstep.
struct LoopRun {
  std::vector<Eigen::Vector3f> trajectory;
  std::vector<double> roi_entropy;  // per whole second, from the stats
  int64_t collisions = 0;
  double distance = 0;
};

LoopRun run_loop(const ExplorerConfig& config, uint64_t seed, double duration) {
  LockstepSim sim(make_builtin_world("two_walls"), config, {duration, seed, 0.2, "oavi"});
  LiveExplorer live(config, "oavi");
  auto stats = [&](double t) {
    if (auto j = live.stats_if_due(t)) sim.record_stats(*j);
  };
  live.human_view(through_messages(sim.human_view(), config.map.human.camera));
  stats(0.0);
  std::vector<TimedState> plan;
  for (int64_t k = 0;; ++k) {
    const double t = seconds(stamp(sim.time(k)));
    live.odometry(t, state_from_odometry(odometry_from_state(sim.state(), stamp(t), "map", "base_link")));
    if (sim.plan_step(k)) {
      const std::optional<Plan> p = live.plan_if_due();
      EXPECT_TRUE(p) << "no plan at step " << k;
      if (!p) break;
      plan = states_from_trajectory(trajectory_from_plan(*p, "map", "base_link"));
      stats(p->t);
    }
    if (k == sim.steps()) break;
    const DepthFrame f = through_messages(sim.robot_frame(k), config.map.robot.camera);
    EXPECT_EQ(live.robot_frame(f).fate, FrameFate::kFused) << k;
    stats(f.t);
    sim.fly(k, plan);
  }
  LoopRun r;
  r.trajectory = sim.trajectory();
  for (int s = 0; s <= static_cast<int>(duration); ++s) {
    const nlohmann::json* j = sim.stats_at(s);
    EXPECT_NE(j, nullptr) << "no stats at " << s << " s";
    r.roi_entropy.push_back(j ? j->at("roi_entropy_bits").get<double>() : NAN);
  }
  r.collisions = sim.collisions();
  r.distance = sim.distance_m();
  return r;
}

// The loop equals `coexplore trial` (run_trial) with the same seed: the same
// primitive at every plan, so the same positions to rounding, and ROI entropy
// within 0.5 % (the image path rounds points differently from the trial's
// world-frame points: a few cells per frame see a ray end in their neighbour).
TEST(LockstepSim, InProcessLoopEqualsTheTrial) {
  testing::TempDir dir;
  const double duration = 8.0;
  const StudyConfig study = testing::sim_study_config(dir, duration);
  const World world = make_builtin_world("two_walls");
  const TrialOutcome trial = run_trial(world, "oavi", 0, study.trial);
  const LoopRun loop = run_loop(testing::sim_config(), 0, duration);
  ASSERT_EQ(loop.trajectory.size(), trial.trajectory.size());
  double worst = 0;
  for (size_t k = 0; k < loop.trajectory.size(); ++k) worst = std::max(worst, double((loop.trajectory[k] - trial.trajectory[k]).norm()));
  EXPECT_LT(worst, 1e-4) << "positions differ by up to " << worst << " m";
  ASSERT_EQ(loop.roi_entropy.size(), trial.series.size());
  double worst_entropy = 0;
  for (size_t s = 0; s < trial.series.size(); ++s) {
    EXPECT_NEAR(loop.roi_entropy[s], trial.series[s].roi_entropy, 5e-3 * trial.series[s].roi_entropy) << s;
    worst_entropy = std::max(worst_entropy, std::fabs(loop.roi_entropy[s] - trial.series[s].roi_entropy) / trial.series[s].roi_entropy);
  }
  std::printf("in-process loop vs trial: positions within %.3g m, ROI entropy within %.3g (relative)\n", worst, worst_entropy);
  EXPECT_EQ(loop.collisions, trial.summary.collisions);
  EXPECT_EQ(loop.collisions, 0);
  EXPECT_GT(loop.distance, 1.0);
  EXPECT_LT(loop.roi_entropy.back(), loop.roi_entropy.front());
}

TEST(LockstepSim, StartsWhereTheTrialStartsAndStepsAtTheMappingRate) {
  const ExplorerConfig config = testing::sim_config();
  const World world = make_builtin_world("two_walls");
  LockstepSim sim(world, config, {2.0, 5, 0.2, "oavi"});
  TrialConfig trial;
  trial.planner = config.planner;
  const RayScene scene(world.mesh);
  EXPECT_EQ(sim.state().position, trial_start_position(world, scene, 5, trial));
  EXPECT_EQ(sim.state().yaw, world.human_yaw());
  EXPECT_EQ(sim.steps(), 20);
  EXPECT_TRUE(sim.plan_step(0));
  EXPECT_FALSE(sim.plan_step(5));
  EXPECT_TRUE(sim.plan_step(20));
  EXPECT_DOUBLE_EQ(sim.time(7), 0.7);
  const DepthFrame f = sim.robot_frame(3);
  EXPECT_EQ(f.t, sim.time(3));
  EXPECT_TRUE(f.world_from_camera.isApprox(camera_pose_from_yaw(sim.state().position, sim.state().yaw)));
}

TEST(LockstepSim, FliesThePlanHoversPastItsEndAndCountsContacts) {
  const ExplorerConfig config = testing::sim_config();
  LockstepSim sim(make_builtin_world("two_walls"), config, {3.0, 0, 0.2, "oavi"});
  const Eigen::Vector3d start = sim.state().position;
  std::vector<TimedState> plan;
  for (int j = 0; j <= 2; ++j) {
    TimedState s{0.1 * j, RobotState::At(start + Eigen::Vector3d(0.1 * j, 0, 0), 0.0)};
    s.state.v_x = 1.0;
    plan.push_back(s);
  }
  sim.fly(0, plan);
  EXPECT_EQ(sim.state().position, plan[1].state.position);
  EXPECT_EQ(sim.state().v_x, 1.0);
  sim.fly(1, plan);
  sim.fly(2, plan);  // past the end: the last pose, at rest
  EXPECT_EQ(sim.state().position, plan[2].state.position);
  EXPECT_EQ(sim.state().v_x, 0.0);
  EXPECT_NEAR(sim.distance_m(), 0.2, 1e-12);
  EXPECT_EQ(sim.collisions(), 0);
  // Into the floor: every step in contact counts.
  std::vector<TimedState> down = {{0.4, RobotState::At({start.x(), start.y(), 0.2}, 0.0)}};
  sim.fly(3, down);
  EXPECT_EQ(sim.collisions(), 1);
  EXPECT_THROW(sim.fly(30, down), std::invalid_argument);
}

TEST(LockstepSim, WritesATrialFolderFromTheStatsItReceived) {
  testing::TempDir dir;
  const ExplorerConfig config = testing::sim_config();
  LockstepSim sim(make_builtin_world("two_walls"), config, {1.0, 0, 0.2, "oavi"});
  sim.record_stats({{"t", 0.0}, {"roi_entropy_bits", 100.0}, {"map_entropy_bits", 1000.0}});
  sim.record_stats({{"t", 0.5}, {"roi_entropy_bits", 1.0}, {"map_entropy_bits", 1.0}});  // not a whole second: ignored
  sim.record_stats({{"t", 1.0}, {"roi_entropy_bits", 60.0}, {"map_entropy_bits", 900.0}});
  for (int64_t k = 0; k < sim.steps(); ++k) sim.fly(k, {});
  sim.write_outputs(dir.path());
  const auto rows = read_timeseries_csv(dir / "timeseries.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].roi_entropy, 60.0);
  const std::optional<TrialSummary> s = read_finished_trial(dir.path());
  ASSERT_TRUE(s);
  EXPECT_EQ(s->roi_entropy_initial, 100.0);
  EXPECT_EQ(s->roi_entropy_final, 60.0);
  EXPECT_EQ(s->env, "two_walls");
  EXPECT_TRUE(std::filesystem::exists(dir / "trajectory.ply"));
}

TEST(LockstepSim, RejectsBadOptions) {
  const ExplorerConfig config = testing::sim_config();
  const World world = make_builtin_world("two_walls");
  EXPECT_THROW(LockstepSim(world, config, {0.0, 0, 0.2, ""}), std::invalid_argument);
  EXPECT_THROW(LockstepSim(world, config, {1.0, 0, -1.0, ""}), std::invalid_argument);
  ExplorerConfig odd = config;
  odd.planner.mapping_rate_hz = 7.5;
  EXPECT_THROW(LockstepSim(world, odd, {1.0, 0, 0.2, ""}), std::invalid_argument);
}

}  // namespace
}  // namespace coexplore
