#include "coexplore/ros/bag_frames.h"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>

#include "coexplore/ros/conversions.h"
#include "coexplore/ros/lockstep_sim.h"
#include "coexplore/ros/test/ros_test_util.h"
#include "coexplore/sensor/frames.h"

namespace coexplore::ros1 {
namespace {

geometry_msgs::TransformStamped stamped(const Eigen::Isometry3d& pose, double t, const std::string& parent,
                                        const std::string& child) {
  geometry_msgs::TransformStamped s;
  s.header.stamp = stamp(t);
  s.header.frame_id = parent;
  s.child_frame_id = child;
  s.transform = transform(pose);
  return s;
}

tf2_msgs::TFMessage tf_message(const geometry_msgs::TransformStamped& s) {
  tf2_msgs::TFMessage m;
  m.transforms.push_back(s);
  return m;
}

DepthImage image_of(float z) { return DepthImage{848, 480, std::vector<float>(848 * 480, z)}; }

class BagFramesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    body_camera_.linear() = body_R_camera();
    rosbag::Bag bag(path_.string(), rosbag::bagmode::Write);
    auto statics = tf_message(stamped(body_camera_, 0.0, "base_link", "robot_optical"));
    bag.write("/tf_static", stamp(0.1), statics);
    bag.write("/tf", stamp(0.5), tf_message(stamped(human_, 0.5, "map", "human_optical")));
    for (int k = 1; k <= 2; ++k) bag.write("/tf", stamp(k), tf_message(stamped(body(k), k, "map", "base_link")));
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

// A bag of a simulated run (written with the rosbag API as the simulator node
// publishes it) reads back to the frames the live engine fused: the same map,
// cell for cell. What `coexplore replay --bag` will build on.
TEST(BagReplay, ABagOfALockstepRunGivesTheLiveMapCellForCell) {
  testing::TempDir dir;
  const ExplorerConfig config = testing::sim_config();
  LockstepSim sim(make_builtin_world("two_walls"), config, {3.0, 0, 0.2, "oavi"});
  LiveExplorer live(config, "oavi");
  rosbag::Bag bag((dir / "run.bag").string(), rosbag::bagmode::Write);
  // What the node receives: the image, its camera info and the pose as tf2 holds it.
  auto record = [&](const DepthFrame& f, const std::string& ns, const std::string& frame,
                    const DepthCamera& configured, double latency) {
    sensor_msgs::Image image = image_from_depth(f.depth);
    sensor_msgs::CameraInfo info = info_from_camera(f.camera);
    image.header.stamp = info.header.stamp = stamp(f.t);
    image.header.frame_id = info.header.frame_id = frame;
    const ros::Time received = stamp(f.t + latency);  // a bag's record time is after the stamp (and never 0)
    bag.write("/tf", received, tf_message(stamped(f.world_from_camera, f.t, "map", frame)));
    bag.write(ns + "/camera_info", received, info);
    bag.write(ns + "/depth", received, image);
    return frame_from_messages(image, info, isometry(transform(f.world_from_camera)), configured, 0.001);
  };
  ASSERT_EQ(live.human_view(record(sim.human_view(), "/human", "human_optical", config.map.human.camera, 0.005)).fate,
            FrameFate::kFused);
  std::vector<TimedState> plan;
  for (int64_t k = 0; k < sim.steps(); ++k) {
    live.odometry(sim.time(k), sim.state());
    if (const std::optional<Plan> p = live.plan_if_due()) {
      plan = states_from_trajectory(trajectory_from_plan(*p, "map", "base_link"));
    }
    const DepthFrame f = record(sim.robot_frame(k), "/robot", "robot_optical", config.map.robot.camera, 0.01);
    ASSERT_EQ(live.robot_frame(f).fate, FrameFate::kFused);
    sim.fly(k, plan);
  }
  bag.close();
  ASSERT_GT(sim.distance_m(), 0.5);

  Explorer replay(config, "oavi");
  const BagReport r = for_each_bag_frame(dir / "run.bag", {}, config.map, [&](LiveStream s, const DepthFrame& f) {
    if (s == LiveStream::kHuman) replay.add_human_view(f.t, f.world_from_camera, f.depth, f.camera);
    else replay.add_robot_frame(f.t, f.world_from_camera, f.depth, f.camera);
  });
  EXPECT_EQ(r.human, 1);
  EXPECT_EQ(r.robot, sim.steps());
  const OccupancyGrid& a = live.explorer().map();
  const OccupancyGrid& b = replay.map();
  int64_t differ = 0;
  for (int64_t i = 0; i < a.num_cells(); ++i) differ += a.log_odds(i) != b.log_odds(i) || a.roi(i) != b.roi(i);
  EXPECT_EQ(differ, 0) << "of " << a.num_cells() << " cells";
  EXPECT_EQ(a.roi_entropy_bits(), b.roi_entropy_bits());
}

}  // namespace
}  // namespace coexplore::ros1
