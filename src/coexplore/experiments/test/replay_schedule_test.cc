// The replay's schedule: plans and rows generated as it goes (a gap in the
// robot's poses skipped arithmetically, an implausible span refused at once),
// robot frames older than the first view in the first plan's map, frames off
// the grid skipped, velocities never across a dropout, and the progress rule.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "coexplore/experiments/replay.h"
#include "coexplore/experiments/test/replay_test_util.h"

namespace coexplore {
namespace {
using testing::expect_error;
using testing::PlaneAhead;

std::vector<double> stamps(double from, int n, double step) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(from + k * step);
  return v;
}

// Stamps spanning 1e9 s with a handful of lines (nanoseconds read as
// seconds, say): refused before anything is scheduled, not 5e9 events.
TEST(ReplaySchedule, AnImplausibleSpanIsRefusedAtOnce) {
  PlaneAhead s;
  s.write("human", {0.0}, {0.0});
  s.write("robot", {0.0, 1e9}, {0.0, 1e9});
  expect_error<std::runtime_error>([&] { s.replay("human", "robot"); },
                                   "robot/depth.txt: the robot's frames span 1e+09 s");
  expect_error<std::runtime_error>([&] { s.replay("human", "robot"); }, "for 2 frames and 2 poses");
  expect_error<std::runtime_error>([&] { s.replay("human", "robot"); }, "are the stamps in seconds?");
  s.write("robot6", {0.0, 1e6}, {0.0, 1e6});  // the reviewer's 215 MB case
  expect_error<std::runtime_error>([&] { s.replay("human", "robot6"); }, "frames span 1e+06 s");
  // A first view after the robot's last frame: nothing to plan.
  s.write("late", {5.0}, {5.0});
  s.write("short", {0.0, 1.0}, {0.0, 1.0});
  expect_error<std::runtime_error>([&] { s.replay("late", "short"); },
                                   "late/depth.txt: the first human view (t = 5) comes after the robot's last frame");
}

// Two flights 1000 s apart: plans and rows where the robot has poses only,
// the 1997 plan times and 998 rows in the gap counted, never visited.
TEST(ReplaySchedule, PlansAndRowsSkipAGapInThePoses) {
  PlaneAhead s;
  s.config.engine.planner.planning_rate_hz = 2.0;
  s.write("human", {0.0}, {0.0});
  std::vector<double> t = stamps(0.0, 11, 0.1);
  for (double u : stamps(1000.0, 11, 0.1)) t.push_back(u);
  s.write("robot", t, t);
  const ReplayResult r = s.replay("human", "robot");
  ASSERT_EQ(r.plans.size(), 6u);  // 0, 0.5, 1 and 1000, 1000.5, 1001
  EXPECT_EQ(r.plans[3].t, 1000.0);
  EXPECT_EQ(r.counts["plans"]["skipped_no_pose"], 2003 - 6);
  ASSERT_EQ(r.series.size(), 4u);  // 0, 1, 1000, 1001
  EXPECT_EQ(r.series[2].t, 1000.0);
  EXPECT_EQ(r.counts["series"]["skipped_no_pose"], 998);
  EXPECT_EQ(r.counts["robot"]["fused"], 22);
  size_t events = 0, last = 0;
  run_replay(s.config, read_sequence(s.tmp / "human"), read_sequence(s.tmp / "robot"),
             [&](size_t done, size_t total, double) {
               ++events;
               last = total;
               EXPECT_EQ(done, events);
             });
  EXPECT_EQ(events, 1u + 22u + 6u + 4u);
  EXPECT_EQ(last, events);
}

// Robot frames older than the first human view are fused right after it,
// before the first plan and row: those see the same map as an engine fed
// the view and the two earlier frames.
TEST(ReplaySchedule, FramesBeforeTheFirstViewAreInTheFirstPlansMap) {
  PlaneAhead s;
  s.config.max_pose_gap = 1.0;
  s.write("human", {2.0}, {2.0});
  s.write("robot", {0.0, 1.0, 2.0, 3.0}, {0.0, 1.0, 2.0, 3.0});
  const ReplayResult r = s.replay("human", "robot");
  ASSERT_FALSE(r.series.empty());
  ASSERT_FALSE(r.plans.empty());
  ASSERT_EQ(r.plans.front().t, 2.0);
  EXPECT_EQ(r.counts["robot"]["deferred_to_first_view"], 2);

  const DepthCamera human_cam(s.k, 0.0, 10.0, 1), robot_cam(s.k, 0.0, 5.0, 1);
  Explorer view_only(s.config.engine, "oavi");
  view_only.add_human_view(2.0, s.pose, s.depth, human_cam);
  Explorer both(s.config.engine, "oavi");
  both.add_human_view(2.0, s.pose, s.depth, human_cam);
  both.add_robot_frame(0.0, s.pose, s.depth, robot_cam);
  both.add_robot_frame(1.0, s.pose, s.depth, robot_cam);
  ASSERT_LT(both.map().map_entropy_bits(), view_only.map().map_entropy_bits());
  EXPECT_EQ(r.series.front().map_entropy, both.map().map_entropy_bits());
  const Sequence robot = read_sequence(s.tmp / "robot");
  const Plan p = both.plan(2.0, recorded_robot_state(robot.poses, {}, 2.0, 1.0)->state);
  EXPECT_EQ(r.plans.front().chosen, p.library_index);
  EXPECT_EQ(r.plans.front().score, p.score());
}

// A camera posed outside the grid (a recording that wanders past the map):
// that frame is skipped and counted, the others replay.
TEST(ReplaySchedule, FramesOutsideTheGridAreSkippedAndCounted) {
  PlaneAhead s;
  const Eigen::Isometry3d out = camera_pose_from_yaw({9, 0.1, 0.1}, 0.3);
  s.write("human", {0.0}, {0.0});
  s.write("robot", {0.0, 1.0}, {0.0, 1.0}, &out);
  const ReplayResult r = s.replay("human", "robot");
  EXPECT_EQ(r.counts["robot"]["fused"], 1);
  EXPECT_EQ(r.counts["robot"]["skipped_outside_grid"], 1);
  EXPECT_EQ(r.counts["human"]["skipped_outside_grid"], 0);
  EXPECT_EQ(skipped_summary(r.counts["robot"]), "1 outside_grid");
}

// 20 Hz mocap moving +x at 1 m/s, a 2 s dropout (during which the body
// moved 9.9 m), and an isolated sample: a velocity never spans the dropout.
TEST(ReplaySchedule, NoVelocityAcrossADropout) {
  std::vector<StampedPose> v;
  const Eigen::Quaterniond q(camera_pose_from_yaw({0, 0, 0}, 0.0).linear());
  for (auto [t, x] : {std::pair{0.0, 0.0}, {0.05, 0.05}, {0.1, 0.1}, {2.1, 10.0}, {2.15, 10.05}, {5.0, 12.0}}) {
    v.push_back(make_stamped_pose(t, {x, 0, 1}, q.x(), q.y(), q.z(), q.w()));
  }
  const PoseStream poses(v);
  const std::optional<ReplayState> after = recorded_robot_state(poses, {}, 0.12, 0.05);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->source, StateSource::kPosesOneSided);
  EXPECT_NEAR(after->state.v_x, 1.0, 1e-9);  // not (10 - 0.1) / 2
  const std::optional<ReplayState> before = recorded_robot_state(poses, {}, 2.08, 0.05);
  ASSERT_TRUE(before);
  EXPECT_NEAR(before->state.v_x, 1.0, 1e-9);
  EXPECT_EQ(recorded_robot_state(poses, {}, 0.07, 0.05)->source, StateSource::kPoses);
  const std::optional<ReplayState> alone = recorded_robot_state(poses, {}, 5.0, 0.05);
  ASSERT_TRUE(alone);
  EXPECT_EQ(alone->source, StateSource::kPosesAtRest);
  EXPECT_EQ(alone->state.v_x, 0.0);
}

// Progress: a line once per 10 s of wall time, the first after 10 s, for
// few slow events as for many fast ones.
TEST(ReplaySchedule, ProgressOncePerPeriodWhateverTheEventCount) {
  using namespace std::chrono_literals;
  const auto t0 = ProgressThrottle::Clock::time_point{};
  ProgressThrottle few(10s, t0);
  EXPECT_FALSE(few.due(t0 + 9s));  // a short replay stays quiet
  EXPECT_TRUE(few.due(t0 + 30s));  // each of three events taking 30 s gets its line
  EXPECT_TRUE(few.due(t0 + 60s));
  EXPECT_TRUE(few.due(t0 + 90s));
  ProgressThrottle many(10s, t0);
  int lines = 0;
  for (int ms = 0; ms <= 60000; ms += 5) lines += many.due(t0 + std::chrono::milliseconds(ms));  // 12001 events
  EXPECT_EQ(lines, 6);  // at 10, 20, ..., 60 s
}

}  // namespace
}  // namespace coexplore
