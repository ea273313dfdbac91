#include "coexplore/ros/live_explorer.h"

#include <gtest/gtest.h>

#include "coexplore/ros/lockstep_sim.h"
#include "coexplore/ros/test/ros_test_util.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

class LiveExplorerTest : public ::testing::Test {
 protected:
  LiveExplorerTest() : sim_(make_builtin_world("two_walls"), testing::sim_config(), {}) {}

  DepthFrame robot_at(double t) {
    DepthFrame f = sim_.robot_frame(0);
    f.t = t;
    return f;
  }
  int64_t counter(const LiveExplorer& live, const char* key) { return live.stats_json(0)["live"][key].get<int64_t>(); }

  LockstepSim sim_;
  LiveExplorer live_{testing::sim_config(), "oavi"};
};

TEST_F(LiveExplorerTest, FirstPlanWaitsForTheHumanView) {
  live_.odometry(0.0, sim_.state());
  EXPECT_TRUE(live_.plan_pending());
  EXPECT_FALSE(live_.plan_ready());
  EXPECT_FALSE(live_.plan_if_due());
  EXPECT_FALSE(live_.plan_if_due(/*force=*/true));  // not even forced: the engine needs a view
  EXPECT_EQ(live_.human_view(sim_.human_view()).fate, FrameFate::kFused);
  const std::optional<Plan> plan = live_.plan_if_due();
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->t, 0.0);
  EXPECT_FALSE(live_.plan_pending());
}

TEST_F(LiveExplorerTest, NextPlanWaitsForTheRobotStreamUpToOnePeriodBefore) {
  live_.human_view(sim_.human_view());
  live_.odometry(0.0, sim_.state());
  ASSERT_TRUE(live_.plan_if_due());
  live_.odometry(0.5, sim_.state());  // between planning times: no plan
  EXPECT_FALSE(live_.plan_pending());
  const RobotState at1 = live_.explorer().reference_state(1.0);
  live_.odometry(1.0, at1);
  EXPECT_TRUE(live_.plan_pending());
  for (int k = 0; k < 9; ++k) {
    EXPECT_EQ(live_.robot_frame(robot_at(0.1 * k)).fate, FrameFate::kFused) << k;
    EXPECT_FALSE(live_.plan_if_due()) << k;
  }
  live_.robot_frame(robot_at(0.9));
  const std::optional<Plan> plan = live_.plan_if_due();
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->t, 1.0);
  EXPECT_EQ(counter(live_, "plans_on_stale_map"), 0);
  EXPECT_EQ(counter(live_, "plans_from_odometry"), 1);  // the first plan only: the robot tracks the reference
}

TEST_F(LiveExplorerTest, ForcedPlanIsCountedAsStale) {
  live_.human_view(sim_.human_view());
  live_.odometry(0.0, sim_.state());
  ASSERT_TRUE(live_.plan_if_due());
  live_.odometry(1.0, live_.explorer().reference_state(1.0));
  EXPECT_FALSE(live_.plan_if_due());
  ASSERT_TRUE(live_.plan_if_due(/*force=*/true));
  EXPECT_EQ(counter(live_, "plans_on_stale_map"), 1);
}

TEST_F(LiveExplorerTest, EveryFrameOfAFasterCameraIsFusedAndPlansKeepTheirRate) {
  live_.human_view(sim_.human_view());
  live_.odometry(0.0, sim_.state());
  ASSERT_TRUE(live_.plan_if_due());
  for (int k = 0; k <= 30; ++k) EXPECT_EQ(live_.robot_frame(robot_at(k / 30.0)).fate, FrameFate::kFused) << k;
  EXPECT_EQ(live_.explorer().stats()["robot_frames"]["frames"], 31);
  live_.odometry(0.5, live_.explorer().reference_state(0.5));
  EXPECT_FALSE(live_.plan_pending());
  live_.odometry(1.0, live_.explorer().reference_state(1.0));
  EXPECT_TRUE(live_.plan_if_due());
}

TEST_F(LiveExplorerTest, DroppedFramesAreCountedAndStillAdvanceTheRobotStream) {
  live_.human_view(sim_.human_view());
  live_.odometry(0.0, sim_.state());
  ASSERT_TRUE(live_.plan_if_due());
  live_.odometry(1.0, live_.explorer().reference_state(1.0));
  live_.frame_dropped(LiveStream::kRobot, 0.9, DropReason::kNoPose);
  live_.frame_dropped(LiveStream::kHuman, 0.9, DropReason::kNoPose);
  live_.frame_dropped(LiveStream::kRobot, 0.9, DropReason::kBadMessage);
  EXPECT_TRUE(live_.plan_ready());
  EXPECT_EQ(counter(live_, "robot_dropped_no_pose"), 1);
  EXPECT_EQ(counter(live_, "human_dropped_no_pose"), 1);
  EXPECT_EQ(counter(live_, "bad_messages"), 1);
}

TEST_F(LiveExplorerTest, PlansFromTheOdometryWhenTheRobotLeftTheReference) {
  live_.human_view(sim_.human_view());
  live_.odometry(0.0, sim_.state());
  ASSERT_TRUE(live_.plan_if_due());
  RobotState off = live_.explorer().reference_state(1.0);
  off.position.x() += 0.5;  // beyond the 0.3 m tracking tolerance
  off.a_x = 3.0;            // not measured: dropped
  live_.odometry(1.0, off);
  live_.robot_frame(robot_at(0.9));
  const std::optional<Plan> plan = live_.plan_if_due();
  ASSERT_TRUE(plan);
  EXPECT_EQ(counter(live_, "plans_from_odometry"), 2);
  EXPECT_EQ(plan->trajectory.front().position, off.position);
}

TEST_F(LiveExplorerTest, StatsAtMostOncePerPeriodAndTheyCarryTheTime) {
  live_.human_view(sim_.human_view());
  const auto first = live_.stats_if_due(0.0);
  ASSERT_TRUE(first);
  EXPECT_EQ((*first)["t"], 0.0);
  EXPECT_GT((*first)["roi_entropy_bits"].get<double>(), 0.0);
  EXPECT_FALSE(live_.stats_if_due(0.5));
  EXPECT_FALSE(live_.stats_if_due(0.9999));
  EXPECT_TRUE(live_.stats_if_due(1.0));
  EXPECT_FALSE(live_.stats_if_due(0.9));  // a late frame: the periods do not shift
  EXPECT_FALSE(live_.stats_if_due(1.9));
  EXPECT_TRUE(live_.stats_if_due(2.05));
  EXPECT_TRUE(live_.stats_if_due(0.2));  // time went back by more than a period (a restarted clock)
}

TEST_F(LiveExplorerTest, ARejectedFrameSaysWhy) {
  DepthFrame f = sim_.human_view();
  f.world_from_camera.translation().z() = 50.0;  // above the 10 m box
  const FrameResult r = live_.human_view(f);
  EXPECT_EQ(r.fate, FrameFate::kRejected);
  EXPECT_NE(r.error.find("outside the map"), std::string::npos) << r.error;
  EXPECT_EQ(live_.robot_frame(robot_at(0.0)).fate, FrameFate::kDeferred);  // no human view yet
  EXPECT_EQ(counter(live_, "rejected"), 1);
}

TEST_F(LiveExplorerTest, RobotFramesBeforeTheFirstHumanViewWaitForItAndGoInInOrder) {
  // Frames from a moving robot, so that the order they go in matters.
  std::vector<DepthFrame> frames;
  for (int k = 0; k < 3; ++k) {
    frames.push_back(robot_at(0.1 * k));
    frames.back().world_from_camera.translation().x() += 0.2 * k;
  }
  for (const DepthFrame& f : frames) EXPECT_EQ(live_.robot_frame(f).fate, FrameFate::kDeferred);
  EXPECT_EQ(live_.waiting_for(), "no human view yet (3 robot frames wait for it)");
  EXPECT_FALSE(live_.plan_pending());
  ASSERT_EQ(live_.human_view(sim_.human_view()).fate, FrameFate::kFused);
  EXPECT_EQ(counter(live_, "robot_fused"), 3);
  EXPECT_EQ(counter(live_, "robot_deferred_to_first_view"), 3);
  // The map of the view, then the frames in their order.
  LiveExplorer in_order(testing::sim_config(), "oavi");
  in_order.human_view(sim_.human_view());
  for (const DepthFrame& f : frames) ASSERT_EQ(in_order.robot_frame(f).fate, FrameFate::kFused);
  const OccupancyGrid &a = live_.explorer().map(), &b = in_order.explorer().map();
  ASSERT_EQ(a.num_cells(), b.num_cells());
  for (int64_t i = 0; i < a.num_cells(); ++i) ASSERT_EQ(a.log_odds(i), b.log_odds(i)) << i;
  // The deferred frames drive the plans as they go in: the newest is pending.
  const std::optional<Plan> plan = live_.plan_if_due();
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->t, frames.back().t);
}

TEST_F(LiveExplorerTest, AtMostMaxDeferredFramesWaitTheOldestDropped) {
  LiveOptions options;
  options.max_deferred_frames = 2;
  LiveExplorer live(testing::sim_config(), "oavi", options);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(live.robot_frame(robot_at(0.1 * k)).fate, FrameFate::kDeferred);
  live.human_view(sim_.human_view());
  EXPECT_EQ(counter(live, "robot_fused"), 2);
  EXPECT_EQ(counter(live, "robot_dropped_before_view"), 3);
  EXPECT_EQ(live.explorer().stats()["robot_frames"]["frames"], 2);
  options.max_deferred_frames = -1;
  EXPECT_THROW(LiveExplorer(testing::sim_config(), "oavi", options), std::invalid_argument);
}

TEST_F(LiveExplorerTest, AFrameNotLaterThanItsStreamsLastIsRejected) {
  // Unset stamps (all 0) or a replayed message: tf2 holds one pose per stamp,
  // so such a frame would go in at another frame's pose.
  ASSERT_EQ(live_.human_view(sim_.human_view()).fate, FrameFate::kFused);
  const FrameResult again = live_.human_view(sim_.human_view());
  EXPECT_EQ(again.fate, FrameFate::kRejected);
  EXPECT_NE(again.error.find("not later than the last human frame's (0 s)"), std::string::npos) << again.error;
  EXPECT_EQ(live_.robot_frame(robot_at(0.0)).fate, FrameFate::kFused);  // the other stream keeps its own times
  EXPECT_EQ(live_.robot_frame(robot_at(0.0)).fate, FrameFate::kRejected);
  EXPECT_EQ(live_.robot_frame(robot_at(0.3)).fate, FrameFate::kFused);
  EXPECT_EQ(live_.robot_frame(robot_at(0.2)).fate, FrameFate::kRejected);
  EXPECT_EQ(counter(live_, "rejected"), 3);
  EXPECT_EQ(counter(live_, "robot_fused"), 2);
  live_.reset();
  EXPECT_EQ(live_.human_view(sim_.human_view()).fate, FrameFate::kFused);  // time may start again
}

TEST_F(LiveExplorerTest, SaysWhatTheNextPlanWaitsFor) {
  EXPECT_EQ(live_.waiting_for(), "no human view yet");
  live_.human_view(sim_.human_view());
  EXPECT_EQ(live_.waiting_for(), "no robot frame or odometry yet");
  live_.odometry(0.0, sim_.state());
  EXPECT_EQ(live_.waiting_for(), "");  // ready
  ASSERT_TRUE(live_.plan_if_due());
  EXPECT_EQ(live_.waiting_for(), "the next plan is due at t = 1.000 s (the odometry has reached t = 0.000 s)");
  live_.odometry(1.0, live_.explorer().reference_state(1.0));
  EXPECT_EQ(live_.waiting_for(), "the plan at t = 1.000 s waits for a robot frame");
  live_.robot_frame(robot_at(0.5));
  EXPECT_EQ(live_.waiting_for(),
            "the plan at t = 1.000 s waits for the robot frames up to t = 0.900 s (the robot stream has reached t = 0.500 s)");
  live_.robot_frame(robot_at(0.9));
  EXPECT_EQ(live_.waiting_for(), "");
}

TEST_F(LiveExplorerTest, ResetForgetsInputsAndCounters) {
  live_.human_view(sim_.human_view());
  live_.odometry(0.0, sim_.state());
  ASSERT_TRUE(live_.plan_if_due());
  live_.reset();
  EXPECT_EQ(live_.explorer().roi_views().size(), 0u);
  EXPECT_EQ(counter(live_, "plans"), 0);
  live_.odometry(0.0, sim_.state());  // time may start again
  EXPECT_TRUE(live_.plan_pending());
}

TEST_F(LiveExplorerTest, WithoutOdometryTheRobotFramesDriveThePlans) {
  live_.human_view(sim_.human_view());
  int plans = 0;
  for (int k = 0; k <= 25; ++k) {
    ASSERT_EQ(live_.robot_frame(robot_at(k / 10.0)).fate, FrameFate::kFused);
    if (const std::optional<Plan> p = live_.plan_if_due()) {
      EXPECT_NEAR(p->t, 1.0 * plans, 1e-9);  // at the planning rate: 0, 1, 2 s
      ++plans;
    }
  }
  EXPECT_EQ(plans, 3);
  EXPECT_EQ(live_.waiting_for(), "the next plan is due at t = 3.000 s (the robot stream has reached t = 2.500 s)");
  live_.odometry(2.6, sim_.state());  // odometry from now on: frames no longer plan
  live_.robot_frame(robot_at(3.0));
  EXPECT_FALSE(live_.plan_pending());
}

TEST(StateFromCameraPose, HeadingOfTheOpticalAxisAndVelocityBetweenFrames) {
  const Eigen::Isometry3d a = camera_pose_from_yaw({1, 2, 1.5}, 0.5), b = camera_pose_from_yaw({1.1, 2, 1.6}, 0.6);
  const RobotState rest = state_from_camera_pose(0.0, a, std::nullopt);
  EXPECT_NEAR(rest.yaw, 0.5, 1e-12);
  EXPECT_EQ(rest.v_x, 0.0);
  const RobotState s = state_from_camera_pose(1.0, b, std::make_pair(0.5, a));
  EXPECT_NEAR(s.yaw, 0.6, 1e-12);
  EXPECT_NEAR(s.v_x, 0.2 * std::cos(0.6), 1e-12);
  EXPECT_NEAR(s.v_z, 0.2, 1e-12);
  EXPECT_NEAR(s.yaw_rate, 0.2, 1e-12);
}

TEST(LiveOptions, RejectsNegativeSettings) {
  EXPECT_THROW((LiveOptions{-1.0, 1.0}.validate()), std::invalid_argument);
  EXPECT_THROW((LiveOptions{0.3, -1.0}.validate()), std::invalid_argument);
}

}  // namespace
}  // namespace coexplore
