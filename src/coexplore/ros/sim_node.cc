// coexplore_sim_node: LockstepSim as a ROS 1 node. It owns simulated time:
// it publishes /clock, the robot's TF, odometry and depth frames at the
// mapping rate and the human's view at t = 0, and at every planning step it
// waits (in wall time, bounded) for the exploration node's plan stamped at
// that step before it renders and flies on. The run is therefore the same
// whatever the machine's load. Parameters: README.md, section "ROS".
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_msgs/TFMessage.h>

#include <condition_variable>
#include <map>
#include <mutex>

#include "coexplore/ros/conversions.h"
#include "coexplore/ros/node_params.h"
#include "coexplore/ros/lockstep_sim.h"
#include "coexplore/sensor/frames.h"

namespace coexplore::ros1 {
namespace {

geometry_msgs::TransformStamped stamped(const Eigen::Isometry3d& pose, const ros::Time& t, const std::string& parent,
                                        const std::string& child) {
  geometry_msgs::TransformStamped s;
  s.header.stamp = t;
  s.header.frame_id = parent;
  s.child_frame_id = child;
  s.transform = transform(pose);
  return s;
}

class SimNode {
 public:
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh),
        world_frame_(param<std::string>(pnh, "world_frame", "map")),
        body_frame_(param<std::string>(pnh, "body_frame", "base_link")),
        robot_camera_frame_(param<std::string>(pnh, "robot_camera_frame", "robot_camera_optical")),
        human_camera_frame_(param<std::string>(pnh, "human_camera_frame", "human_camera_optical")),
        output_dir_(param<std::string>(pnh, "output_dir", "")),
        encoding_(param<std::string>(pnh, "depth_encoding", "32FC1")),
        depth_scale_(param(pnh, "depth_scale", 0.001)),
        answer_timeout_(param(pnh, "answer_timeout", 30.0)),
        ready_timeout_(param(pnh, "ready_timeout", 60.0)),
        save_map_(param(pnh, "save_map", true)),
        sim_(load_world(param<std::string>(pnh, "world", "two_walls")), config_param(pnh),
             LockstepSimOptions{param(pnh, "duration", 30.0), static_cast<uint64_t>(param(pnh, "seed", 0)),
                                param(pnh, "start_clearance", 0.2), param<std::string>(pnh, "objective", "")}) {
    if (param(pnh, "seed", 0) < 0) throw std::invalid_argument(pnh.resolveName("seed") + " must be >= 0");
    const uint32_t q = 50;  // a planning period's frames (10) fit many times: none is dropped while we wait
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", q);
    tf_pub_ = nh_.advertise<tf2_msgs::TFMessage>("/tf", q);
    tf_static_pub_ = nh_.advertise<tf2_msgs::TFMessage>("/tf_static", q, /*latch=*/true);
    human_depth_pub_ = nh_.advertise<sensor_msgs::Image>("human/depth", q, /*latch=*/true);
    human_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("human/camera_info", q, /*latch=*/true);
    robot_depth_pub_ = nh_.advertise<sensor_msgs::Image>("robot/depth", q);
    robot_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("robot/camera_info", q);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("robot/odometry", q);
    plan_sub_ = nh_.subscribe("plan_trajectory", q, &SimNode::on_plan, this);
    stats_sub_ = nh_.subscribe("stats", q, &SimNode::on_stats, this);
    save_client_ = nh_.serviceClient<std_srvs::Trigger>("save_map");
  }

  // The whole run; false (with the reason logged) when the exploration node
  // did not connect or answer in time.
  bool run() {
    if (!wait_ready()) return false;
    const World& w = sim_.world();
    ROS_INFO("coexplore_sim_node: %s, %ld steps, start (%.2f, %.2f, %.2f)", w.name.c_str(), static_cast<long>(sim_.steps()),
             sim_.state().position.x(), sim_.state().position.y(), sim_.state().position.z());
    publish_clock(0.0);
    // base_link -> camera is fixed: the camera looks along the body's x axis.
    Eigen::Isometry3d body_camera = Eigen::Isometry3d::Identity();
    body_camera.linear() = body_R_camera();
    tf2_msgs::TFMessage statics;
    statics.transforms.push_back(stamped(body_camera, ros::Time(0), body_frame_, robot_camera_frame_));
    tf_static_pub_.publish(statics);
    const DepthFrame human = sim_.human_view();
    publish_tf(stamped(human.world_from_camera, stamp(0.0), world_frame_, human_camera_frame_));
    publish_frame(human, human_camera_frame_, human_depth_pub_, human_info_pub_);
    std::vector<TimedState> plan;
    for (int64_t k = 0;; ++k) {
      const double t = sim_.time(k);
      const ros::Time now = stamp(t);
      publish_clock(t);
      Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
      body.linear() = Eigen::AngleAxisd(sim_.state().yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      body.translation() = sim_.state().position;
      publish_tf(stamped(body, now, world_frame_, body_frame_));
      odom_pub_.publish(odometry_from_state(sim_.state(), now, world_frame_, body_frame_));
      if (sim_.plan_step(k)) {
        if (!wait_plan(now, plan)) return false;
      }
      if (k == sim_.steps()) break;
      publish_frame(sim_.robot_frame(k), robot_camera_frame_, robot_depth_pub_, robot_info_pub_);
      sim_.fly(k, plan);
    }
    finish();
    return true;
  }

 private:
  bool wait_ready() {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(ready_timeout_);
    while (ros::ok() && ros::WallTime::now() < deadline) {
      const bool subscribed = robot_depth_pub_.getNumSubscribers() > 0 && robot_info_pub_.getNumSubscribers() > 0 &&
                              human_depth_pub_.getNumSubscribers() > 0 && human_info_pub_.getNumSubscribers() > 0 &&
                              odom_pub_.getNumSubscribers() > 0 && tf_pub_.getNumSubscribers() > 0;
      const bool answering = plan_sub_.getNumPublishers() > 0 && stats_sub_.getNumPublishers() > 0 &&
                             (!save_map_ || save_client_.exists());
      if (subscribed && answering) return true;
      ros::WallDuration(0.05).sleep();
    }
    ROS_ERROR("coexplore_sim_node: the exploration node did not connect within %.0f s", ready_timeout_);
    return false;
  }

  void publish_clock(double t) {
    rosgraph_msgs::Clock c;
    c.clock = stamp(t);
    clock_pub_.publish(c);
  }

  void publish_tf(const geometry_msgs::TransformStamped& tf) {
    tf2_msgs::TFMessage m;
    m.transforms.push_back(tf);
    tf_pub_.publish(m);
  }

  void publish_frame(const DepthFrame& f, const std::string& frame, ros::Publisher& depth, ros::Publisher& info) {
    sensor_msgs::Image image = image_from_depth(f.depth, encoding_, depth_scale_);
    sensor_msgs::CameraInfo ci = info_from_camera(f.camera);
    image.header.stamp = ci.header.stamp = stamp(f.t);
    image.header.frame_id = ci.header.frame_id = frame;
    info.publish(ci);
    depth.publish(image);
  }

  // The plan stamped `t`, waited for in wall time.
  bool wait_plan(const ros::Time& t, std::vector<TimedState>& plan) {
    std::unique_lock lock(mutex_);
    const bool got = answered_.wait_for(lock, std::chrono::duration<double>(answer_timeout_), [&] {
      return !ros::ok() || plans_.count(t) > 0;
    });
    if (!got || !ros::ok()) {
      ROS_ERROR("coexplore_sim_node: no plan stamped %.3f s within %.0f s", seconds(t), answer_timeout_);
      return false;
    }
    plan = std::move(plans_[t]);
    plans_.erase(plans_.begin(), plans_.upper_bound(t));
    return true;
  }

  void on_plan(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg) {
    std::vector<TimedState> states;
    try {
      states = states_from_trajectory(*msg);
    } catch (const std::exception& e) {
      ROS_ERROR("coexplore_sim_node: plan ignored: %s", e.what());
      return;
    }
    std::lock_guard lock(mutex_);
    plans_[msg->header.stamp] = std::move(states);
    answered_.notify_all();
  }

  void on_stats(const std_msgs::StringConstPtr& msg) {
    nlohmann::json j = nlohmann::json::parse(msg->data, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return;
    std::lock_guard lock(mutex_);
    sim_.record_stats(j);
    answered_.notify_all();
  }

  // The last statistics arrive on their own topic: wait for them, save the
  // map through the exploration node, write the run's outputs.
  void finish() {
    {
      std::unique_lock lock(mutex_);
      answered_.wait_for(lock, std::chrono::duration<double>(answer_timeout_),
                         [&] { return !ros::ok() || sim_.stats_at(sim_.time(sim_.steps())) != nullptr; });
    }
    if (save_map_) {
      std_srvs::Trigger srv;
      if (!save_client_.call(srv) || !srv.response.success) {
        ROS_ERROR("coexplore_sim_node: save_map failed: %s", srv.response.message.c_str());
      }
    }
    std::lock_guard lock(mutex_);
    const TrialSummary s = sim_.summary();
    ROS_INFO("coexplore_sim_node: done: ROI entropy %.0f -> %.0f bits, %.2f m flown, %ld collisions", s.roi_entropy_initial,
             s.roi_entropy_final, s.distance_m, static_cast<long>(s.collisions));
    if (!output_dir_.empty()) sim_.write_outputs(output_dir_);
  }

  ros::NodeHandle nh_;
  const std::string world_frame_, body_frame_, robot_camera_frame_, human_camera_frame_, output_dir_, encoding_;
  const double depth_scale_, answer_timeout_, ready_timeout_;
  const bool save_map_;
  LockstepSim sim_;
  ros::Publisher clock_pub_, tf_pub_, tf_static_pub_, human_depth_pub_, human_info_pub_, robot_depth_pub_,
      robot_info_pub_, odom_pub_;
  ros::Subscriber plan_sub_, stats_sub_;
  ros::ServiceClient save_client_;
  std::mutex mutex_;
  std::condition_variable answered_;
  std::map<ros::Time, std::vector<TimedState>> plans_;
};

}  // namespace
}  // namespace coexplore::ros1

int main(int argc, char** argv) {
  ros::init(argc, argv, "coexplore_sim_node");
  const ros::NodeHandle nh;  // alive until main returns, so that a fatal error is still logged
  try {
    coexplore::ros1::SimNode node{nh, ros::NodeHandle("~")};
    ros::AsyncSpinner spinner(1);  // plans and stats arrive while run() waits
    spinner.start();
    const bool ok = node.run();
    ros::shutdown();
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    ROS_FATAL("coexplore_sim_node: %s", e.what());
    return 1;
  }
}
