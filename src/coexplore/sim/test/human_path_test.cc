// The walking human: position along the polyline at the walking speed, the
// head's yaw following the walk or fixed, relative waypoints, and the check
// that a walk stays clear of the world.
#include "coexplore/sim/human_path.h"

#include <gtest/gtest.h>

#include <cmath>

#include "coexplore/base/test/test_util.h"
#include "coexplore/sensor/frames.h"
#include "coexplore/sim/ray_scene.h"
#include "coexplore/sim/world.h"

namespace coexplore {
namespace {
using testing::expect_error;

const Eigen::Isometry3d kStart = camera_pose_from_yaw({0, -9, 1.85}, M_PI / 2);  // facing +y

HumanWalk walk(std::vector<Eigen::Vector2d> points, double speed, HeadYaw yaw, bool relative = false) {
  HumanWalk w;
  w.waypoints = std::move(points);
  w.speed = speed;
  w.yaw = yaw;
  w.relative = relative;
  return w;
}

TEST(HumanPath, WalksThePolylineAtItsSpeedAndStopsAtTheEnd) {
  const HumanPath p(walk({{-3, -5}, {-3, 0}}, 0.5, HeadYaw::kFollow), kStart);
  EXPECT_DOUBLE_EQ(p.length(), 10.0);  // 5 (3-4-5) + 5
  EXPECT_DOUBLE_EQ(p.duration(), 20.0);
  EXPECT_EQ(p.pose_at(0.0).matrix(), kStart.matrix());  // the paper's view at t = 0
  EXPECT_NEAR((p.pose_at(5.0).translation() - Eigen::Vector3d(-1.5, -7, 1.85)).norm(), 0, 1e-12);
  EXPECT_NEAR((p.pose_at(10.0).translation() - Eigen::Vector3d(-3, -5, 1.85)).norm(), 0, 1e-12);
  EXPECT_NEAR((p.pose_at(15.0).translation() - Eigen::Vector3d(-3, -2.5, 1.85)).norm(), 0, 1e-12);
  EXPECT_NEAR((p.pose_at(99.0).translation() - Eigen::Vector3d(-3, 0, 1.85)).norm(), 0, 1e-12);
  EXPECT_THROW(p.pose_at(-1.0), std::invalid_argument);
}

TEST(HumanPath, HeadFollowsTheSegmentOrKeepsTheStartOrientation) {
  const HumanPath follow(walk({{-3, -5}, {-3, 0}}, 0.5, HeadYaw::kFollow), kStart);
  EXPECT_NEAR(camera_yaw(follow.pose_at(5.0)), std::atan2(4.0, -3.0), 1e-12);  // along (-3, 4)
  EXPECT_NEAR(camera_yaw(follow.pose_at(15.0)), M_PI / 2, 1e-12);
  EXPECT_NEAR(camera_yaw(follow.pose_at(99.0)), M_PI / 2, 1e-12);  // the last segment's heading
  // Still a camera frame: level, y down.
  EXPECT_NEAR(follow.pose_at(5.0).linear().col(1).z(), -1.0, 1e-12);
  const HumanPath fixed(walk({{-3, -5}}, 0.5, HeadYaw::kFixed), kStart);
  EXPECT_LT((fixed.pose_at(5.0).linear() - kStart.linear()).norm(), 1e-15);
}

TEST(HumanPath, RelativeWaypointsAreForwardAndLeftOfTheStart) {
  // Facing +y: forward is +y, left is -x.
  const HumanPath p(walk({{2, 1}}, 1.0, HeadYaw::kFixed, true), kStart);
  EXPECT_NEAR((p.points().back() - Eigen::Vector3d(-1, -7, 1.85)).norm(), 0, 1e-12);
}

TEST(HumanPath, RejectsBadWalks) {
  EXPECT_THROW(HumanPath(walk({{1, 1}}, 0.0, HeadYaw::kFollow), kStart), std::invalid_argument);
  EXPECT_THROW(HumanPath(walk({{1, 1}}, NAN, HeadYaw::kFollow), kStart), std::invalid_argument);
  EXPECT_THROW(HumanPath(walk({{NAN, 1}}, 1.0, HeadYaw::kFollow), kStart), std::invalid_argument);
  EXPECT_THROW(HumanPath(walk({{1, 1}, {1, 1}}, 1.0, HeadYaw::kFollow), kStart), std::invalid_argument);
  const HumanPath still(HumanWalk{}, kStart);
  EXPECT_EQ(still.duration(), 0.0);
  EXPECT_EQ(still.pose_at(7.0).matrix(), kStart.matrix());
}

// A waypoint far outside the world is refused by name, before check_clear
// would sample its 1e9 m in 5 cm steps.
TEST(HumanPath, AWaypointOutsideTheWorldIsRefused) {
  const World w = make_builtin_world("single_wall");
  const HumanPath far(walk({{-4, -6.5}, {1e9, 0}}, 1.0, HeadYaw::kFollow), w.human_pose);
  expect_error<std::invalid_argument>([&] { far.check_inside(w.box); },
                                      "waypoint 1 (1e+09, 0) at head height 1.85 lies outside the world's box");
  EXPECT_NO_THROW(HumanPath(walk({{-4, -6.5}}, 1.0, HeadYaw::kFollow), w.human_pose).check_inside(w.box));
}

TEST(HumanPath, AWalkThroughAWallIsRefused) {
  const World w = make_builtin_world("single_wall");  // a wall across x in [-3, 3] at y = -5
  const RayScene scene(w.mesh);
  const HumanPath through(walk({{0, 0}}, 1.0, HeadYaw::kFollow), w.human_pose);
  expect_error<std::invalid_argument>([&] { through.check_clear(scene, 0.3); }, "passes within 0.3 m");
  const HumanPath around(walk({{-4, -6.5}, {-5.2, -1.5}}, 1.0, HeadYaw::kFollow), w.human_pose);
  EXPECT_NO_THROW(around.check_clear(scene, 0.3));
}

// Hostile walks from a config: far away, absurdly long, absurdly slow. Each
// is refused (or checked) at once, never a loop of 10^16 samples.
TEST(HumanPath, FarLongAndSlowWalksAreBoundedBeforeSampling) {
  const World w = make_builtin_world("single_wall");
  const RayScene scene(w.mesh);
  const HumanPath far(walk({{-4, -6.5}, {1e15, 0}}, 1.0, HeadYaw::kFollow), w.human_pose);
  try {
    far.check_inside(w.box);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_EQ(m, "waypoint 1 (1e+15, 0) at head height 1.85 lies outside the world's box [-15, 15] x [-15, 15] x [0, 10]");
  }
  expect_error<std::invalid_argument>([&] { far.check_clear(scene, 0.3); }, "m long, more than 1000000 m");
  const HumanPath around(walk({{-4, -6.5}, {-5.2, -1.5}}, 1.0, HeadYaw::kFollow), w.human_pose);
  EXPECT_NO_THROW(around.check_inside(w.box));
  // A denormal speed: t * speed underflows, s / speed would overflow; the check samples by arc length.
  const HumanPath slow(walk({{-4, -6.5}, {-5.2, -1.5}}, 1e-310, HeadYaw::kFollow), w.human_pose);
  EXPECT_NO_THROW(slow.check_clear(scene, 0.3));
  EXPECT_LT((slow.pose_at(1e6).translation() - w.human_pose.translation()).norm(), 1e-12);
}

}  // namespace
}  // namespace coexplore
