// `coexplore replay --bag`'s input: a bag of a lockstep run replays through
// the replay driver to the live run's map, cell for cell, with the replay's
// outputs; frames without a transform among others are counted; a topic the
// bag lacks, a file that is no bag or is cut short, and images without any
// transform are one-line errors naming the bag.
#include "coexplore/ros/bag_replay.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>

#include "coexplore/ros/test/lockstep_bag.h"
#include "coexplore/ros/test/ros_test_util.h"
#include "coexplore/sensor/frames.h"

namespace coexplore::ros1 {
namespace {
namespace fs = std::filesystem;
using coexplore::testing::expect_error;

void expect_same_cells(const OccupancyGrid& a, const OccupancyGrid& b) {
  ASSERT_EQ(a.num_cells(), b.num_cells());
  int64_t differ = 0;
  for (int64_t i = 0; i < a.num_cells(); ++i) differ += a.log_odds(i) != b.log_odds(i) || a.roi(i) != b.roi(i);
  EXPECT_EQ(differ, 0) << "of " << a.num_cells() << " cells";
  EXPECT_EQ(a.roi_entropy_bits(), b.roi_entropy_bits());
  EXPECT_EQ(a.map_entropy_bits(), b.map_entropy_bits());
}

// A lockstep run of `seconds` in two_walls with OAVI, recorded into `bag`; the live engine's map stays in `live`.
void record(const fs::path& bag, double seconds, LiveExplorer& live, bool with_tf = true, double* distance = nullptr) {
  const ExplorerConfig config = coexplore::testing::sim_config();
  LockstepSim sim(make_builtin_world("two_walls"), config, {seconds, 0, 0.2, "oavi"});
  rosbag::Bag out(bag.string(), rosbag::bagmode::Write);
  ASSERT_TRUE(coexplore::testing::record_lockstep_run(out, sim, live, config, with_tf));
  if (distance) *distance = sim.distance_m();
}

TEST(BagReplay, ABagOfALockstepRunReplaysToTheLiveMapCellForCell) {
  coexplore::testing::TempDir dir;
  const ExplorerConfig config = coexplore::testing::sim_config();
  LiveExplorer live(config, "oavi");
  double distance = 0;
  record(dir / "run.bag", 3.0, live, true, &distance);
  ASSERT_GT(distance, 0.5);
  // The frames as the engine takes them ...
  Explorer direct(config, "oavi");
  const BagReport rep = for_each_bag_frame(dir / "run.bag", {}, config.map, [&](LiveStream s, const DepthFrame& f) {
    if (s == LiveStream::kHuman) direct.add_human_view(f.t, f.world_from_camera, f.depth, f.camera);
    else direct.add_robot_frame(f.t, f.world_from_camera, f.depth, f.camera);
  });
  EXPECT_EQ(rep.human, 1);
  EXPECT_EQ(rep.robot, 30);
  expect_same_cells(live.explorer().map(), direct.map());
  // ... and through the replay driver, as `coexplore replay --bag` runs it.
  const ReplayConfig rc = load_replay_config(coexplore::testing::sim_config_path());
  const ReplayResult r = run_replay(rc, bag_replay_input(dir / "run.bag", {}, rc));
  expect_same_cells(live.explorer().map(), r.explorer->map());
  EXPECT_EQ(r.counts["human"]["fused"], 1);
  EXPECT_EQ(r.counts["robot"]["fused"], 30);
  EXPECT_EQ(r.counts["robot"]["skipped_no_transform"], 0);
  ASSERT_EQ(r.plans.size(), 3u);  // 1 Hz from t = 0 until the last frame (2.9 s)
  EXPECT_EQ(r.counts["plans"]["from_poses"], 3);
  for (const PlanRow& p : r.plans) EXPECT_NE(p.outcome, "invalid_state") << p.t;
  EXPECT_EQ(r.series.size(), 4u);  // 0 to 3 s: one mapping period past the last frame
  write_replay_outputs(r, dir / "out");
  for (const char* f : {"plans.csv", "timeseries.csv", "map.bt", "cells.ply", "stats.json"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  }
}

TEST(BagReplay, BadBagsAreOneLineErrorsNamingThem) {
  coexplore::testing::TempDir dir;
  const ReplayConfig rc = load_replay_config(coexplore::testing::sim_config_path());
  LiveExplorer a(rc.engine, "oavi"), b(rc.engine, "oavi");
  record(dir / "run.bag", 0.5, a);
  record(dir / "no_tf.bag", 0.5, b, false);
  BagTopics other;
  other.robot = "nope/depth";
  expect_error<std::runtime_error>([&] { bag_replay_input(dir / "run.bag", other, rc); },
                                   "run.bag: no messages on /nope/depth (the bag holds: /human/camera_info "
                                   "(sensor_msgs/CameraInfo), /human/depth (sensor_msgs/Image)");
  expect_error<std::runtime_error>([&] { bag_replay_input(dir / "no_tf.bag", {}, rc); },
                                   "no_tf.bag:/human/depth: none of its 1 frames has a transform from 'map' to its "
                                   "frame");
  coexplore::testing::write_text(dir / "not.bag", "hello");
  expect_error<std::runtime_error>([&] { bag_replay_input(dir / "not.bag", {}, rc); },
                                   "not.bag: not a ROS 1 bag of format 2.0");
  {  // A bag's own topic names are escaped and listed 20 at most: one line whatever the bag holds.
    rosbag::Bag odd((dir / "odd.bag").string(), rosbag::bagmode::Write);
    for (int i = 0; i < 25; ++i) odd.write(fmt::format("/t{:02d}\x1b[2J\n", i), stamp(1.0), sensor_msgs::CameraInfo());
  }
  expect_error<std::runtime_error>([&] { bag_replay_input(dir / "odd.bag", {}, rc); },
                                   "(the bag holds: /t00\\x1b[2J\\x0a (sensor_msgs/CameraInfo), /t01");
  expect_error<std::runtime_error>([&] { bag_replay_input(dir / "odd.bag", {}, rc); },
                                   "/t19\\x1b[2J\\x0a (sensor_msgs/CameraInfo) and 5 more)");
  const std::string bytes = coexplore::testing::read_text(dir / "run.bag");
  coexplore::testing::write_text(dir / "cut.bag", bytes.substr(0, bytes.size() / 2));
  try {
    bag_replay_input(dir / "cut.bag", {}, rc);
    FAIL() << "a bag cut in half read";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cut.bag: "), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

// The bag of bag_frames_test's fixture: robot frames at 1, 1.5 and 2 s with
// a pose, one at 3 s past the transforms and a camera info alone.
TEST(BagReplay, FramesWithoutATransformAmongOthersAreCounted) {
  coexplore::testing::TempDir dir;
  const Eigen::Isometry3d human = camera_pose_from_yaw({0.0, -9.0, 1.85}, M_PI / 2);
  {
    rosbag::Bag bag((dir / "few.bag").string(), rosbag::bagmode::Write);
    bag.write("/tf", stamp(0.5), coexplore::testing::tf_message(human, 0.5, "map", "h"));
    for (double t : {1.0, 2.0}) {
      bag.write("/tf", stamp(t), coexplore::testing::tf_message(camera_pose_from_yaw({t, -2, 1.5}, 0.3), t, "map", "r"));
    }
    auto frame = [&](const std::string& ns, double t, const std::string& id, const DepthCamera& camera) {
      sensor_msgs::Image image = image_from_depth(DepthImage{848, 480, std::vector<float>(848 * 480, 3.0f)});
      sensor_msgs::CameraInfo info = info_from_camera(camera);
      image.header.stamp = info.header.stamp = stamp(t);
      image.header.frame_id = info.header.frame_id = id;
      bag.write(ns + "/depth", stamp(t + 0.01), image);
      bag.write(ns + "/camera_info", stamp(t + 0.01), info);
    };
    frame("/human", 0.5, "h", DepthCamera::D455(10.0, 4));
    for (double t : {1.0, 1.5, 2.0, 3.0}) frame("/robot", t, "r", DepthCamera::D455(5.0, 8));
  }
  const ReplayConfig rc = load_replay_config(coexplore::testing::sim_config_path());
  const ReplayInput in = bag_replay_input(dir / "few.bag", {}, rc);
  EXPECT_EQ(in.robot.total, 4);
  EXPECT_EQ(in.robot.frames.size(), 3u);
  EXPECT_EQ(in.robot.skipped["skipped_no_transform"], 1);
  EXPECT_EQ(in.robot_poses.size(), 3u);
  EXPECT_NEAR(in.robot.frames[1].pose.position.x(), 1.5, 1e-12);  // tf2 interpolates between 1 and 2 s
  const ReplayResult r = run_replay(rc, in);
  EXPECT_EQ(r.counts["robot"]["fused"], 3);
  EXPECT_EQ(r.counts["robot"]["skipped_no_transform"], 1);
  EXPECT_EQ(skipped_summary(r.counts["robot"]), "1 no_transform");
  EXPECT_EQ(r.plans.size(), 2u);  // at 1 and 2 s
}

}  // namespace
}  // namespace coexplore::ros1
