#include "coexplore/ros/bag_frames.h"

#include <gtest/gtest.h>
#include <rosbag/bag.h>

#include "coexplore/ros/conversions.h"
#include "coexplore/ros/test/lockstep_bag.h"
#include "coexplore/ros/test/ros_test_util.h"
#include "coexplore/sensor/frames.h"

namespace coexplore::ros1 {
namespace {

DepthImage image_of(float z) { return DepthImage{848, 480, std::vector<float>(848 * 480, z)}; }

class BagFramesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    body_camera_.linear() = body_R_camera();
    rosbag::Bag bag(path_.string(), rosbag::bagmode::Write);
    auto statics = testing::tf_message(body_camera_, 0.0, "base_link", "robot_optical");
    bag.write("/tf_static", stamp(0.1), statics);
    bag.write("/tf", stamp(0.5), testing::tf_message(human_, 0.5, "map", "human_optical"));
    for (int k = 1; k <= 2; ++k) bag.write("/tf", stamp(k), testing::tf_message(body(k), k, "map", "base_link"));
    write_frame(bag, "/human", 0.5, "human_optical", 4.0f, DepthCamera::D455(10.0, 4), /*info_first=*/true);
    write_frame(bag, "/robot", 1.0, "robot_optical", 2.0f, DepthCamera::D455(5.0, 8), false);
    write_frame(bag, "/robot", 1.5, "robot_optical", 2.5f, DepthCamera::D455(5.0, 8), true);   // pose interpolated
    write_frame(bag, "/robot", 2.0, "robot_optical", 3.0f, DepthCamera::D455(5.0, 8), false);
    write_frame(bag, "/robot", 3.0, "robot_optical", 1.0f, DepthCamera::D455(5.0, 8), false);  // past the tf: dropped
    sensor_msgs::CameraInfo lonely = info_from_camera(DepthCamera::D455(5.0, 8));
    lonely.header.stamp = stamp(3.5);
    bag.write("/robot/camera_info", stamp(3.5), lonely);
    bag.close();
  }

  Eigen::Isometry3d body(double k) const {
    Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
    b.linear() = Eigen::AngleAxisd(0.3 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    b.translation() = Eigen::Vector3d(k, -2.0, 1.5);
    return b;
  }

  void write_frame(rosbag::Bag& bag, const std::string& ns, double t, const std::string& frame, float z,
                   const DepthCamera& camera, bool info_first) {
    sensor_msgs::Image image = image_from_depth(image_of(z));
    sensor_msgs::CameraInfo info = info_from_camera(camera);
    image.header.stamp = info.header.stamp = stamp(t);
    image.header.frame_id = info.header.frame_id = frame;
    if (info_first) bag.write(ns + "/camera_info", stamp(t), info);
    bag.write(ns + "/depth", stamp(t + 0.01), image);
    if (!info_first) bag.write(ns + "/camera_info", stamp(t + 0.02), info);
  }

  testing::TempDir dir_;
  std::filesystem::path path_ = dir_ / "run.bag";
  Eigen::Isometry3d body_camera_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d human_ = camera_pose_from_yaw({0.0, -9.0, 1.85}, M_PI / 2);
};

TEST_F(BagFramesTest, ReadsPairedFramesWithTheirPosesInOrder) {
  const MapConfig sensors = testing::sim_config().map;
  std::vector<std::pair<LiveStream, DepthFrame>> frames;
  const BagReport r = for_each_bag_frame(path_, {}, sensors, [&](LiveStream s, const DepthFrame& f) {
    frames.emplace_back(s, f);
  });
  EXPECT_EQ(r.human, 1);
  EXPECT_EQ(r.robot, 3);
  EXPECT_EQ(r.dropped_no_pose, 1);
  EXPECT_EQ(r.unmatched, 1);
  EXPECT_EQ(r.bad, 0);
  EXPECT_EQ(r.human_stream.frames, 1);
  EXPECT_EQ(r.robot_stream.dropped_no_pose, 1);
  EXPECT_EQ(r.robot_stream.unmatched, 1);
  EXPECT_EQ(r.human_stream.unmatched, 0);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0].first, LiveStream::kHuman);
  EXPECT_EQ(frames[0].second.t, 0.5);
  EXPECT_TRUE(frames[0].second.world_from_camera.isApprox(human_, 1e-12));
  EXPECT_EQ(frames[0].second.camera.max_range(), sensors.human.camera.max_range());
  EXPECT_EQ(frames[0].second.depth.at(10, 10), 4.0f);
  const double times[3] = {1.0, 1.5, 2.0};
  for (int i = 0; i < 3; ++i) {
    const DepthFrame& f = frames[i + 1].second;
    EXPECT_EQ(frames[i + 1].first, LiveStream::kRobot);
    EXPECT_EQ(f.t, times[i]);
    EXPECT_EQ(f.camera.downsample(), sensors.robot.camera.downsample());
    EXPECT_EQ(f.depth.at(400, 200), 2.0f + 0.5f * i);
  }
  // At a recorded stamp the pose is map <- base_link <- camera exactly; between
  // two, tf2 interpolates (linear in position).
  EXPECT_TRUE(frames[1].second.world_from_camera.isApprox(body(1) * body_camera_, 1e-12));
  EXPECT_TRUE(frames[3].second.world_from_camera.isApprox(body(2) * body_camera_, 1e-12));
  EXPECT_NEAR(frames[2].second.world_from_camera.translation().x(), 1.5, 1e-12);
}

TEST_F(BagFramesTest, OtherTopicsAndAMissingFile) {
  BagTopics topics;
  topics.robot = "robot/none";  // no such topic: only the human view
  const BagReport r = for_each_bag_frame(path_, topics, testing::sim_config().map, [](LiveStream, const DepthFrame&) {});
  EXPECT_EQ(r.human, 1);
  EXPECT_EQ(r.robot, 0);
  EXPECT_EQ(camera_info_topic("robot/depth"), "/robot/camera_info");
  EXPECT_EQ(camera_info_topic("/a/b/image_rect"), "/a/b/camera_info");
  testing::write_text(dir_ / "not.bag", "hello");
  try {
    for_each_bag_frame(dir_ / "not.bag", {}, testing::sim_config().map, [](LiveStream, const DepthFrame&) {});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not.bag"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coexplore::ros1
