#pragma once
// A lockstep simulator run recorded into a bag as the simulator node
// publishes it (written with the rosbag API, no master): what the bag tests
// and `coexplore replay --bag`'s command-line test replay.

#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>

#include <string>
#include <vector>

#include "coexplore/ros/conversions.h"
#include "coexplore/ros/lockstep_sim.h"

namespace coexplore::testing {

using ros1::frame_from_messages;
using ros1::image_from_depth;
using ros1::info_from_camera;
using ros1::isometry;
using ros1::stamp;
using ros1::states_from_trajectory;
using ros1::trajectory_from_plan;
using ros1::transform;

inline tf2_msgs::TFMessage tf_message(const Eigen::Isometry3d& pose, double t, const std::string& parent,
                                      const std::string& child) {
  geometry_msgs::TransformStamped s;
  s.header.stamp = stamp(t);
  s.header.frame_id = parent;
  s.child_frame_id = child;
  s.transform = transform(pose);
  tf2_msgs::TFMessage m;
  m.transforms.push_back(s);
  return m;
}

/// Runs `sim` with `live` for all its steps, writing into `bag` what the node
/// receives: each image (32FC1) with its camera info and its pose on /tf
/// (map <- the optical frame), recorded a few ms after its stamp; `with_tf`
/// false leaves the transforms out. Returns false when the live engine
/// refused a frame.
inline bool record_lockstep_run(rosbag::Bag& bag, LockstepSim& sim, LiveExplorer& live, const ExplorerConfig& config,
                                bool with_tf = true) {
  auto record = [&](const DepthFrame& f, const std::string& ns, const std::string& frame,
                    const DepthCamera& configured, double latency) {
    sensor_msgs::Image image = image_from_depth(f.depth);
    sensor_msgs::CameraInfo info = info_from_camera(f.camera);
    image.header.stamp = info.header.stamp = stamp(f.t);
    image.header.frame_id = info.header.frame_id = frame;
    const ros::Time received = stamp(f.t + latency);  // a bag's record time is after the stamp (and never 0)
    if (with_tf) bag.write("/tf", received, tf_message(f.world_from_camera, f.t, "map", frame));
    bag.write(ns + "/camera_info", received, info);
    bag.write(ns + "/depth", received, image);
    return frame_from_messages(image, info, isometry(transform(f.world_from_camera)), configured, 0.001);
  };
  if (live.human_view(record(sim.human_view(), "/human", "human_optical", config.map.human.camera, 0.005)).fate !=
      FrameFate::kFused) {
    return false;
  }
  std::vector<TimedState> plan;
  for (int64_t k = 0; k < sim.steps(); ++k) {
    live.odometry(sim.time(k), sim.state());
    if (const std::optional<Plan> p = live.plan_if_due()) {
      plan = states_from_trajectory(trajectory_from_plan(*p, "map", "base_link"));
    }
    const DepthFrame f = record(sim.robot_frame(k), "/robot", "robot_optical", config.map.robot.camera, 0.01);
    if (live.robot_frame(f).fate != FrameFate::kFused) return false;
    sim.fly(k, plan);
  }
  return true;
}

}  // namespace coexplore::testing
