#include "coexplore/planning/motion_primitive.h"

#include <gtest/gtest.h>

#include <cmath>

#include "coexplore/planning/primitive_library.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

RobotState moving_state() {
  RobotState s = RobotState::At({1.0, -2.0, 1.5}, 0.7);
  s.v_x = 0.5;
  s.v_z = -0.1;
  s.yaw_rate = -0.12;
  s.a_x = 0.3;
  s.a_z = 0.05;
  s.yaw_accel = 0.2;
  return s;
}

TEST(MotionPrimitive, StraightWithoutBlendEndsVTAhead) {
  const RobotState s = RobotState::At({1, 2, 3}, 0.4);
  const MotionPrimitive p(s, {0.75, 0.2, 0.0}, 2.0, 0.0);
  const Eigen::Vector3d expect = s.position + Eigen::Vector3d(std::cos(0.4), std::sin(0.4), 0) * 1.5 +
                                 Eigen::Vector3d(0, 0, 0.4);
  EXPECT_LT((p.end_state().position - expect).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(p.end_state().yaw, 0.4);
  EXPECT_DOUBLE_EQ(p.end_state().v_x, 0.75);
}

TEST(MotionPrimitive, StraightFromRestWithBlendLosesHalfTheBlend) {
  // From rest the Hermite ramp averages u1/2 over the blend: distance v (T - tau/2).
  const RobotState s = RobotState::At({0, 0, 1}, 0.0);
  const MotionPrimitive p(s, {0.75, 0.0, 0.0}, 2.0, 0.5);
  EXPECT_NEAR(p.end_state().position.x(), 0.75 * (2.0 - 0.25), 1e-12);
  EXPECT_NEAR(p.end_state().position.y(), 0.0, 1e-15);
}

TEST(MotionPrimitive, ConstantYawRateArcMatchesCircle) {
  const double v = 0.6, w = 0.25, T = 3.0, yaw0 = -1.1;
  const RobotState s = RobotState::At({2, 3, 1}, yaw0);
  const MotionPrimitive p(s, {v, 0.1, w}, T, 0.0);
  const double r = v / w;
  const Eigen::Vector2d centre = s.position.head<2>() + r * Eigen::Vector2d(-std::sin(yaw0), std::cos(yaw0));
  const Eigen::Vector2d end = centre + r * Eigen::Vector2d(std::sin(yaw0 + w * T), -std::cos(yaw0 + w * T));
  EXPECT_LT((p.end_state().position.head<2>() - end).norm(), 1e-12);
  EXPECT_NEAR(p.end_state().position.z(), 1.0 + 0.1 * T, 1e-12);
  EXPECT_NEAR(p.end_state().yaw, yaw0 + w * T, 1e-12);
  // Every intermediate point is on the circle too.
  for (double t = 0; t <= T; t += 0.1)
    EXPECT_NEAR((p.state_at(t).position.head<2>() - centre).norm(), r, 1e-12);
}

TEST(MotionPrimitive, ContinuousWithPreviousStateAtZero) {
  const RobotState s = moving_state();
  const MotionPrimitive p(s, {0.75, 0.25, 0.25}, 2.0, 0.5);
  const RobotState a = p.state_at(0.0);
  EXPECT_LT((a.position - s.position).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(a.v_x, s.v_x);
  EXPECT_DOUBLE_EQ(a.v_z, s.v_z);
  EXPECT_DOUBLE_EQ(a.yaw_rate, s.yaw_rate);
  EXPECT_NEAR(a.a_x, s.a_x, 1e-12);
  EXPECT_NEAR(a.a_z, s.a_z, 1e-12);
  EXPECT_NEAR(a.yaw_accel, s.yaw_accel, 1e-12);
  // Just after 0 the velocity is still close to the previous one.
  const RobotState b = p.state_at(1e-6);
  EXPECT_LT((b.world_velocity() - s.world_velocity()).norm(), 1e-5);
  // And the finite-difference velocity matches.
  const Eigen::Vector3d fd = (p.state_at(1e-5).position - s.position) / 1e-5;
  EXPECT_LT((fd - s.world_velocity()).norm(), 1e-4);
}

TEST(MotionPrimitive, VelocityAndAccelerationContinuousAtBlendEnd) {
  const MotionPrimitive p(moving_state(), {0.75, 0.25, -0.25}, 2.0, 0.5);
  const RobotState a = p.state_at(0.5 - 1e-7), b = p.state_at(0.5 + 1e-7);
  EXPECT_LT((a.world_velocity() - b.world_velocity()).norm(), 1e-6);
  EXPECT_LT((a.world_acceleration() - b.world_acceleration()).norm(), 1e-5);
  EXPECT_NEAR(b.a_x, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(b.v_x, 0.75);
}

TEST(MotionPrimitive, DerivativesAreConsistentWithPose) {
  const MotionPrimitive p(moving_state(), {0.75, 0.25, -0.25}, 2.0, 0.5);
  const double h = 1e-5;
  for (double t : {0.05, 0.2, 0.37, 0.49, 0.8, 1.5, 1.9}) {
    const RobotState m = p.state_at(t), lo = p.state_at(t - h), hi = p.state_at(t + h);
    const Eigen::Vector3d v_fd = (hi.position - lo.position) / (2 * h);
    EXPECT_LT((v_fd - m.world_velocity()).norm(), 1e-7) << t;
    const Eigen::Vector3d a_fd = (hi.world_velocity() - lo.world_velocity()) / (2 * h);
    EXPECT_LT((a_fd - m.world_acceleration()).norm(), 1e-6) << t;
    EXPECT_NEAR((hi.yaw - lo.yaw) / (2 * h), m.yaw_rate, 1e-8) << t;
  }
}

TEST(MotionPrimitive, PositionMatchesFineNumericalIntegration) {
  const MotionPrimitive p(moving_state(), {0.75, 0.25, -0.25}, 2.0, 0.8);
  // Trapezoid rule on the (closed-form) velocities, 200k steps.
  const int n = 200000;
  Eigen::Vector3d x = p.start().position;
  Eigen::Vector3d v_prev = p.state_at(0).world_velocity();
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d v = p.state_at(2.0 * k / n).world_velocity();
    x += 0.5 * (v + v_prev) * (2.0 / n);
    v_prev = v;
    if (k == n / 5) {  // t = 0.4, inside the blend
      EXPECT_LT((x - p.state_at(0.4).position).norm(), 1e-9);
    }
  }
  EXPECT_LT((x - p.end_state().position).norm(), 1e-9);
}

TEST(MotionPrimitive, SamplesAreCloseEnoughAndSpanThePrimitive) {
  const PrimitiveLibrary lib(PrimitiveLibraryConfig::PaperSim());
  RobotState s = moving_state();
  s.a_x = 2.0;  // a large initial acceleration makes the Hermite overshoot
  for (const MotionPrimitive& p : lib.forward(s)) {
    for (double step : {0.15, 0.1, 0.05}) {
      const auto pts = p.sample_positions(step);
      ASSERT_GE(pts.size(), 2u);
      EXPECT_LT((pts.front() - p.start().position).norm(), 1e-15);
      EXPECT_LT((pts.back() - p.end_state().position).norm(), 1e-12);
      const auto times = p.sample_times(step);
      ASSERT_EQ(times.size(), pts.size());
      for (size_t i = 1; i < pts.size(); ++i) {
        EXPECT_LE((pts[i] - pts[i - 1]).norm(), step);
        EXPECT_LT((pts[i] - p.state_at(times[i]).position).norm(), 1e-12);
        // The arc between samples is no longer than the step either.
        const double tm = 0.5 * (times[i] + times[i - 1]);
        EXPECT_LE((p.state_at(tm).position - pts[i - 1]).norm(), step);
      }
    }
  }
  EXPECT_THROW(lib.hover(s).sample_positions(0.0), std::invalid_argument);
}

// The sample count is computed in floating point and bounded: a speed that
// would need more than kMaxPrimitiveSamples samples (or an int beyond 2^31)
// is refused instead of overflowing or exhausting memory.
TEST(MotionPrimitive, SampleCountIsBounded) {
  const RobotState rest = RobotState::At({0, 0, 0}, 0.0);
  const double limit = static_cast<double>(kMaxPrimitiveSamples);
  // At rest with no blend the speed bound is the command: ceil(v * 1 s / 1 m) samples.
  EXPECT_EQ(MotionPrimitive(rest, {limit, 0, 0}, 1.0, 0.0).sample_times(1.0).size(), kMaxPrimitiveSamples + 1);
  EXPECT_THROW(MotionPrimitive(rest, {limit + 0.5, 0, 0}, 1.0, 0.0).sample_times(1.0), std::invalid_argument);
  RobotState fast = rest;
  fast.v_z = 1e300;  // far past 2^31 samples
  const MotionPrimitive p(fast, {0.75, 0.0, 0.0}, 2.0, 0.5);
  try {
    p.sample_positions(0.15);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("samples"), std::string::npos) << e.what();
  }
}

TEST(MotionPrimitive, ChainedPrimitivesAreAccelerationContinuous) {
  const PrimitiveLibrary lib(PrimitiveLibraryConfig::PaperSim());
  RobotState s = RobotState::At({0, 0, 2}, 0.0);
  for (int step = 0; step < 5; ++step) {
    const auto fwd = lib.forward(s);
    const MotionPrimitive& a = fwd[(step * 7) % fwd.size()];
    const RobotState mid = a.state_at(1.0);
    const MotionPrimitive b = lib.forward(mid)[(step * 5 + 3) % fwd.size()];
    const RobotState b0 = b.state_at(0.0);
    EXPECT_LT((b0.world_velocity() - mid.world_velocity()).norm(), 1e-12);
    EXPECT_LT((b0.world_acceleration() - mid.world_acceleration()).norm(), 1e-12);
    s = mid;
  }
}

TEST(MotionPrimitive, EndViewpointIsForwardCameraAtEndPose) {
  const MotionPrimitive p(RobotState::At({1, 1, 1}, 0.3), {0.5, 0.0, 0.2}, 2.0, 0.5);
  const Eigen::Isometry3d v = p.end_viewpoint();
  const Eigen::Isometry3d ref = camera_pose_from_yaw(p.end_state().position, p.end_state().yaw);
  EXPECT_TRUE(v.isApprox(ref));
  // Camera z (optical axis) along the heading.
  const Eigen::Vector3d z = v.linear().col(2);
  EXPECT_NEAR(z.x(), std::cos(p.end_state().yaw), 1e-12);
  EXPECT_NEAR(z.y(), std::sin(p.end_state().yaw), 1e-12);
}

TEST(MotionPrimitive, RejectsBadArguments) {
  const RobotState s;
  EXPECT_THROW(MotionPrimitive(s, {0.5, 0, 0}, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(MotionPrimitive(s, {0.5, 0, 0}, -1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(MotionPrimitive(s, {0.5, 0, 0}, 1.0, 1.5), std::invalid_argument);
  EXPECT_THROW(MotionPrimitive(s, {0.5, 0, 0}, 1.0, -0.1), std::invalid_argument);
  EXPECT_THROW(MotionPrimitive(s, {NAN, 0, 0}, 1.0, 0.1), std::invalid_argument);
  RobotState bad = s;
  bad.yaw = INFINITY;
  EXPECT_THROW(MotionPrimitive(bad, {0.5, 0, 0}, 1.0, 0.1), std::invalid_argument);
  // The message names the bad value.
  try {
    MotionPrimitive(s, {0.5, 0, 0}, -2.0, 0.0);
    ADD_FAILURE() << "a negative duration was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coexplore
