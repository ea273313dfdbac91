#include "coexplore/ros/conversions.h"

#include <gtest/gtest.h>

#include <boost/make_shared.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "coexplore/ros/camera_info_buffer.h"
#include "coexplore/ros/lockstep_sim.h"
#include "coexplore/ros/node_params.h"
#include "coexplore/ros/test/ros_test_util.h"
#include "coexplore/sensor/frames.h"

namespace coexplore::ros1 {
namespace {

DepthImage ramp(int w, int h) {
  DepthImage d{w, h, std::vector<float>(static_cast<size_t>(w) * h)};
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) d.depth[static_cast<size_t>(v) * w + u] = (u + v) % 5 == 0 ? 0.0f : 0.25f + 0.013f * u + 0.07f * v;
  return d;
}

TEST(DepthImageConversion, Float32RoundTripIsExactAndNonReturnsBecomeZero) {
  DepthImage d = ramp(7, 5);
  d.depth[3] = std::numeric_limits<float>::quiet_NaN();
  d.depth[4] = -1.0f;
  d.depth[5] = std::numeric_limits<float>::infinity();
  const sensor_msgs::Image img = image_from_depth(d, "32FC1");
  EXPECT_EQ(img.encoding, "32FC1");
  EXPECT_EQ(img.step, 7u * 4u);
  const DepthImage back = depth_from_image(img, 0.001);
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  for (size_t i = 0; i < d.depth.size(); ++i) {
    const float want = i >= 3 && i <= 5 ? 0.0f : d.depth[i];
    EXPECT_EQ(back.depth[i], want) << i;
  }
}

TEST(DepthImageConversion, Uint16RoundTripKeepsDepthToHalfAUnit) {
  const DepthImage d = ramp(9, 4);
  const double scale = 0.001;
  const DepthImage back = depth_from_image(image_from_depth(d, "16UC1", scale), scale);
  for (size_t i = 0; i < d.depth.size(); ++i) {
    EXPECT_NEAR(back.depth[i], d.depth[i], 0.5 * scale + 1e-6) << i;
    EXPECT_EQ(back.depth[i] == 0.0f, d.depth[i] == 0.0f) << i;
  }
  // 70 m at 1 mm per unit does not fit in 16 bits: no return, never a wrapped value.
  DepthImage far{1, 1, {70.0f}};
  EXPECT_EQ(depth_from_image(image_from_depth(far, "16UC1", scale), scale).depth[0], 0.0f);
}

TEST(DepthImageConversion, ReadsBigEndianRowsWithPadding) {
  sensor_msgs::Image img;
  img.width = 2;
  img.height = 2;
  img.encoding = "16UC1";
  img.is_bigendian = 1;
  img.step = 6;  // 2 bytes of padding per row
  img.data = {0x03, 0xE8, 0x00, 0x00, 0xAA, 0xBB,   // 1000, 0
              0x07, 0xD0, 0x0B, 0xB8, 0xCC, 0xDD};  // 2000, 3000
  const DepthImage d = depth_from_image(img, 0.001);
  EXPECT_FLOAT_EQ(d.at(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(d.at(1, 0), 0.0f);
  EXPECT_FLOAT_EQ(d.at(0, 1), 2.0f);
  EXPECT_FLOAT_EQ(d.at(1, 1), 3.0f);
}

TEST(DepthImageConversion, RejectsWhatItCannotRead) {
  sensor_msgs::Image img = image_from_depth(ramp(4, 3), "32FC1");
  sensor_msgs::Image bad = img;
  bad.encoding = "rgb8";
  EXPECT_THROW(depth_from_image(bad, 0.001), std::invalid_argument);
  bad = img;
  bad.data.resize(bad.data.size() - 1);
  EXPECT_THROW(depth_from_image(bad, 0.001), std::invalid_argument);
  bad = img;
  bad.step = 8;
  EXPECT_THROW(depth_from_image(bad, 0.001), std::invalid_argument);
  bad = image_from_depth(ramp(4, 3), "16UC1");
  EXPECT_THROW(depth_from_image(bad, 0.0), std::invalid_argument);
  EXPECT_THROW(image_from_depth(ramp(4, 3), "8UC1"), std::invalid_argument);
}

TEST(CameraInfoConversion, RoundTripKeepsIntrinsicsAndTakesRangesFromTheConfig) {
  const DepthCamera camera = DepthCamera::D455(5.0, 2);
  const DepthCamera configured = DepthCamera::D455(7.0, 8, 0.3);
  const DepthCamera back = camera_from_info(info_from_camera(camera), configured);
  EXPECT_EQ(back.intrinsics().width, 848);
  EXPECT_EQ(back.intrinsics().height, 480);
  EXPECT_EQ(back.intrinsics().fx, camera.intrinsics().fx);
  EXPECT_EQ(back.intrinsics().fy, camera.intrinsics().fy);
  EXPECT_EQ(back.intrinsics().cx, camera.intrinsics().cx);
  EXPECT_EQ(back.intrinsics().cy, camera.intrinsics().cy);
  EXPECT_EQ(back.max_range(), 7.0);
  EXPECT_EQ(back.min_range(), 0.3);
  EXPECT_EQ(back.downsample(), 8);
}

TEST(CameraInfoConversion, RejectsDistortionSkewBinningAndBadFocalLengths) {
  const DepthCamera camera = DepthCamera::D455(5.0, 2);
  sensor_msgs::CameraInfo info = info_from_camera(camera);
  info.D[0] = 0.1;
  EXPECT_THROW(camera_from_info(info, camera), std::invalid_argument);
  info = info_from_camera(camera);
  info.K[1] = 0.5;
  EXPECT_THROW(camera_from_info(info, camera), std::invalid_argument);
  info = info_from_camera(camera);
  info.binning_x = 2;
  EXPECT_THROW(camera_from_info(info, camera), std::invalid_argument);
  info = info_from_camera(camera);
  info.K[0] = 0.0;
  EXPECT_THROW(camera_from_info(info, camera), std::invalid_argument);
}

TEST(FrameConversion, ImageAndInfoGiveTheEnginesFrameAndTheSamePoints) {
  const DepthCamera camera = DepthCamera::D455(5.0, 4);
  DepthImage depth{848, 480, std::vector<float>(848 * 480)};
  for (size_t i = 0; i < depth.depth.size(); ++i) depth.depth[i] = i % 7 == 0 ? 0.0f : 0.5f + 0.001f * static_cast<float>(i % 3000);
  const Eigen::Isometry3d pose = camera_pose_from_yaw({1.0, -2.0, 1.5}, 0.7);
  sensor_msgs::Image img = image_from_depth(depth);
  sensor_msgs::CameraInfo info = info_from_camera(camera);
  img.header.stamp = info.header.stamp = stamp(12.5);
  const DepthFrame f = frame_from_messages(img, info, pose, camera, 0.001);
  EXPECT_EQ(f.t, 12.5);
  EXPECT_TRUE(f.world_from_camera.isApprox(pose, 0.0));
  const auto want = camera.depth_to_points(depth, pose, NoReturnPolicy::kMaxRange);
  const auto got = f.camera.depth_to_points(f.depth, f.world_from_camera, NoReturnPolicy::kMaxRange);
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], want[i]) << i;
  info.header.stamp = stamp(12.6);
  EXPECT_THROW(frame_from_messages(img, info, pose, camera, 0.001), std::invalid_argument);
}

TEST(FrameConversion, AnImageWithTheConfiguredCameraMustHaveItsSize) {
  const DepthCamera camera(Intrinsics{6, 4, 5.0, 5.0, 2.5, 1.5}, 0.1, 5.0, 1);
  sensor_msgs::Image img = image_from_depth(ramp(6, 4));
  img.header.stamp = stamp(3.25);
  const Eigen::Isometry3d pose = camera_pose_from_yaw({1.0, 2.0, 1.5}, 0.3);
  const DepthFrame f = frame_from_image(img, camera, pose, 0.001);
  EXPECT_EQ(f.t, 3.25);
  EXPECT_EQ(f.camera.intrinsics().fx, 5.0);
  EXPECT_EQ(f.depth.depth, depth_from_image(img, 0.001).depth);
  const sensor_msgs::Image other = image_from_depth(ramp(8, 4));
  try {
    frame_from_image(other, camera, pose, 0.001);
    FAIL() << "no error for an image of another size";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "image is 8x4, the camera 6x4");
  }
}

TEST(FrameIds, Tf2NamesHaveNoLeadingSlash) {
  EXPECT_EQ(tf2_frame_id("/robot_camera_optical"), "robot_camera_optical");
  EXPECT_EQ(tf2_frame_id("map"), "map");
  EXPECT_EQ(tf2_frame_id("a/b"), "a/b");
  EXPECT_EQ(tf2_frame_id(""), "");
  // A lookup under the tf1 name finds what tf2 stored from a tf1-style transform.
  tf2::BufferCore tf;
  geometry_msgs::TransformStamped t;
  t.header.frame_id = "/map";
  t.child_frame_id = "/cam";
  t.header.stamp = stamp(1.0);
  t.transform.rotation.w = 1.0;
  ASSERT_TRUE(tf.setTransform(t, "test"));
  EXPECT_FALSE(transform_at(tf, "map", "/cam", stamp(1.0)));
  EXPECT_TRUE(transform_at(tf, tf2_frame_id("/map"), tf2_frame_id("/cam"), stamp(1.0)));
}

TEST(SimilarTopics, TheSameTailInAnotherNamespace) {
  const std::vector<std::string> published = {"/human/depth", "/coexplore/human/depth", "/a/b/human/depth",
                                              "/xhuman/depth", "/human/depth/x", "/robot/depth"};
  EXPECT_EQ(similar_topics(published, "/coexplore/human/depth", "human/depth"),
            (std::vector<std::string>{"/human/depth", "/a/b/human/depth"}));
  EXPECT_TRUE(similar_topics({"/robot/depth"}, "/robot/depth", "robot/depth").empty());
}

TEST(CameraInfoBuffer, FindsTheImagesOwnOrTheNewestAndKeepsABoundedNumber) {
  CameraInfoBuffer infos(3);
  EXPECT_TRUE(infos.empty());
  EXPECT_FALSE(infos.latest());
  for (int k = 0; k < 5; ++k) {
    auto m = boost::make_shared<sensor_msgs::CameraInfo>();
    m->header.stamp = stamp(0.1 * k);
    m->width = static_cast<uint32_t>(10 + k);
    infos.add(m);
  }
  infos.add(nullptr);
  EXPECT_EQ(infos.size(), 3u);
  EXPECT_EQ(infos.at(stamp(0.3))->width, 13u);
  EXPECT_FALSE(infos.at(stamp(0.1)));  // gone: the oldest go first
  EXPECT_FALSE(infos.at(stamp(0.35)));
  EXPECT_EQ(infos.latest()->width, 14u);
  EXPECT_THROW(CameraInfoBuffer(0), std::invalid_argument);
}

TEST(PoseConversion, TransformRoundTripAndNormalisation) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 50; ++i) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    p.translation() = Eigen::Vector3d(10 * u(rng), 10 * u(rng), 10 * u(rng));
    const Eigen::Isometry3d back = isometry(transform(p));
    EXPECT_LT((back.matrix() - p.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  }
  geometry_msgs::Transform tf;
  tf.rotation.w = 2.0;  // not unit: normalised
  EXPECT_TRUE(isometry(tf).linear().isIdentity(0.0));
  tf.rotation.w = 0.0;
  EXPECT_THROW(isometry(tf), std::invalid_argument);
  tf.rotation.w = 1.0;
  tf.translation.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(isometry(tf), std::invalid_argument);
}

TEST(PoseConversion, TransformAtStampZeroIsNeverALaterTransform) {
  auto sample = [](double t, double x) {
    geometry_msgs::TransformStamped s;
    s.header.stamp = ros::Time().fromSec(t);
    s.header.frame_id = "map";
    s.child_frame_id = "cam";
    s.transform.translation.x = x;
    s.transform.rotation.w = 1.0;
    return s;
  };
  tf2::BufferCore later;
  later.setTransform(sample(1.0, 5.0), "test");
  EXPECT_FALSE(transform_at(later, "map", "cam", ros::Time(0)));  // tf2 alone would answer with t = 1's
  EXPECT_FALSE(transform_at(later, "map", "cam", stamp(2.0)));    // no extrapolation
  tf2::BufferCore only_zero;
  only_zero.setTransform(sample(0.0, 3.0), "test");
  ASSERT_TRUE(transform_at(only_zero, "map", "cam", ros::Time(0)));
  EXPECT_EQ(transform_at(only_zero, "map", "cam", ros::Time(0))->transform.translation.x, 3.0);
  tf2::BufferCore both;
  both.setTransform(sample(0.0, 3.0), "test");
  both.setTransform(sample(1.0, 5.0), "test");
  EXPECT_NEAR(transform_at(both, "map", "cam", ros::Time(0))->transform.translation.x, 3.0, 1e-8);
  EXPECT_EQ(transform_at(both, "map", "cam", stamp(0.5))->transform.translation.x, 4.0);
  EXPECT_FALSE(transform_at(both, "map", "other", stamp(0.5)));
}

TEST(OdometryConversion, RoundTripKeepsTheStateButAccelerations) {
  RobotState s = RobotState::At({1.5, -2.25, 1.85}, 2.9);
  s.v_x = 0.6;
  s.v_z = -0.1;
  s.yaw_rate = 0.25;
  s.a_x = 0.3;
  const RobotState back = state_from_odometry(odometry_from_state(s, stamp(3.0), "map", "base_link"));
  EXPECT_EQ(back.position, s.position);
  EXPECT_NEAR(back.yaw, s.yaw, 1e-15);
  EXPECT_EQ(back.v_x, s.v_x);
  EXPECT_EQ(back.v_z, s.v_z);
  EXPECT_EQ(back.yaw_rate, s.yaw_rate);
  EXPECT_EQ(back.a_x, 0.0);
  nav_msgs::Odometry bad = odometry_from_state(s, stamp(3.0), "map", "base_link");
  bad.twist.twist.linear.x = std::numeric_limits<double>::infinity();
  EXPECT_THROW(state_from_odometry(bad), std::invalid_argument);
}

TEST(TimeConversion, StampsAreWholeNanoseconds) {
  EXPECT_EQ(stamp(1.5).sec, 1u);
  EXPECT_EQ(stamp(1.5).nsec, 500000000u);
  for (int k = 0; k < 400; ++k) EXPECT_NEAR(seconds(stamp(k / 10.0)), k / 10.0, 1e-9) << k;
  EXPECT_THROW(stamp(-0.1), std::invalid_argument);
  EXPECT_THROW(stamp(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

// A real plan: two_walls' human view, the robot at its seeded start.
class PlanConversion : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const ExplorerConfig config = testing::sim_config();
    LockstepSim sim(make_builtin_world("two_walls"), config, {});
    explorer_ = new Explorer(config, "oavi");
    const DepthFrame h = sim.human_view();
    explorer_->add_human_view(h.t, h.world_from_camera, h.depth, h.camera);
    plan_ = new Plan(explorer_->plan(4.0, sim.state()));
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete explorer_;
  }
  static Explorer* explorer_;
  static Plan* plan_;
};
Explorer* PlanConversion::explorer_ = nullptr;
Plan* PlanConversion::plan_ = nullptr;

TEST_F(PlanConversion, PathHoldsTheSamplesWithTheirTimes) {
  const nav_msgs::Path path = path_from_plan(*plan_, "map");
  EXPECT_EQ(path.header.frame_id, "map");
  EXPECT_EQ(seconds(path.header.stamp), 4.0);
  ASSERT_EQ(path.poses.size(), plan_->trajectory.size());
  ASSERT_GE(path.poses.size(), 2u);
  for (size_t i = 0; i < path.poses.size(); ++i) {
    const TrajectorySample& s = plan_->trajectory[i];
    const auto& p = path.poses[i].pose;
    EXPECT_EQ(Eigen::Vector3d(p.position.x, p.position.y, p.position.z), s.position) << i;
    EXPECT_NEAR(std::remainder(yaw_of(p.orientation) - s.yaw, 2 * M_PI), 0.0, 1e-12) << i;
    EXPECT_NEAR(seconds(path.poses[i].header.stamp), s.t, 1e-9) << i;
  }
}

TEST_F(PlanConversion, TrajectoryRoundTripGivesThePrimitivesStates) {
  const auto traj = trajectory_from_plan(*plan_, "map", "base_link");
  EXPECT_EQ(traj.joint_names, std::vector<std::string>{"base_link"});
  const std::vector<TimedState> states = states_from_trajectory(traj);
  ASSERT_EQ(states.size(), plan_->trajectory.size());
  for (size_t i = 0; i < states.size(); ++i) {
    const double offset = plan_->trajectory[i].t - plan_->t;
    const RobotState want = plan_->chosen().state_at(offset);
    const RobotState& got = states[i].state;
    EXPECT_NEAR(states[i].t, plan_->trajectory[i].t, 1e-9);
    EXPECT_EQ(got.position, plan_->trajectory[i].position) << i;
    EXPECT_NEAR(std::remainder(got.yaw - want.yaw, 2 * M_PI), 0.0, 1e-12) << i;
    EXPECT_NEAR(got.v_x, want.v_x, 1e-12) << i;
    EXPECT_NEAR(got.v_z, want.v_z, 1e-12) << i;
    EXPECT_NEAR(got.yaw_rate, want.yaw_rate, 1e-12) << i;
    EXPECT_NEAR(got.a_x, want.a_x, 1e-12) << i;
    EXPECT_NEAR(got.yaw_accel, want.yaw_accel, 1e-12) << i;
  }
  auto bad = traj;
  bad.points[1].transforms.clear();
  EXPECT_THROW(states_from_trajectory(bad), std::invalid_argument);
  bad = traj;
  std::swap(bad.points[0].time_from_start, bad.points[1].time_from_start);
  EXPECT_THROW(states_from_trajectory(bad), std::invalid_argument);
}

TEST_F(PlanConversion, CandidateMarkersColourByScoreAndGreyOutInfeasibleOnes) {
  const PlanResult& r = plan_->result;
  const auto markers = candidate_markers(r, "map", stamp(4.0));
  ASSERT_EQ(markers.markers.size(), r.candidates.size() + 1);
  EXPECT_EQ(markers.markers[0].action, visualization_msgs::Marker::DELETEALL);
  int best = -1;
  for (size_t i = 0; i < r.candidates.size(); ++i) {
    const auto& m = markers.markers[i + 1];
    const CandidateEvaluation& c = r.candidates[i];
    EXPECT_EQ(m.type, visualization_msgs::Marker::LINE_STRIP);
    EXPECT_GE(m.points.size(), 2u);
    if (!c.feasible()) {
      EXPECT_EQ(m.color.r, m.color.b) << i;
    }
    if (c.feasible() && c.scored() && (best < 0 || c.score > r.candidates[best].score)) best = static_cast<int>(i);
    EXPECT_EQ(m.scale.x > 0.05, static_cast<int>(i) == r.chosen) << i;
  }
  ASSERT_GE(best, 0);
  EXPECT_EQ(markers.markers[best + 1].color.r, 1.0f);  // the highest score is red
}

TEST(CloudConversion, RoundTripAndBadClouds) {
  const std::vector<Eigen::Vector3f> pts = {{1, 2, 3}, {-0.5f, 0.25f, 9.75f}, {0, 0, 0}};
  const sensor_msgs::PointCloud2 cloud = cloud_from_points(pts, "map", stamp(1.0));
  EXPECT_EQ(cloud.width, 3u);
  EXPECT_EQ(points_from_cloud(cloud), pts);
  EXPECT_TRUE(points_from_cloud(cloud_from_points({}, "map", stamp(0.0))).empty());
  sensor_msgs::PointCloud2 bad = cloud;
  bad.data.pop_back();
  EXPECT_THROW(points_from_cloud(bad), std::invalid_argument);
  bad = cloud;
  bad.fields.pop_back();
  EXPECT_THROW(points_from_cloud(bad), std::invalid_argument);
}

}  // namespace
}  // namespace coexplore::ros1
