// coexplore_node: the exploration engine as a ROS 1 node. Only the wiring
// lives here (parameters, topics, tf2, services); messages are converted by
// conversions.h and every decision is LiveExplorer's, so a ROS 2 node is this
// file rewritten. Topics and parameters: README.md, section "ROS".
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/Empty.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <optional>

#include "coexplore/ros/conversions.h"
#include "coexplore/ros/node_params.h"
#include "coexplore/ros/live_explorer.h"

namespace coexplore::ros1 {
namespace {

using ImagePtr = sensor_msgs::ImageConstPtr;
using InfoPtr = sensor_msgs::CameraInfoConstPtr;
using Sync = message_filters::TimeSynchronizer<sensor_msgs::Image, sensor_msgs::CameraInfo>;

// One camera stream: an Image and CameraInfo pair matched by stamp.
struct CameraStream {
  CameraStream(ros::NodeHandle& nh, const std::string& ns, uint32_t queue)
      : image(nh, ns + "/depth", queue), info(nh, ns + "/camera_info", queue), sync(image, info, queue) {}
  message_filters::Subscriber<sensor_msgs::Image> image;
  message_filters::Subscriber<sensor_msgs::CameraInfo> info;
  Sync sync;
  bool warned = false;  // about a missing transform
};

class ExplorerNode {
 public:
  ExplorerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh),
        world_frame_(param<std::string>(pnh, "world_frame", "map")),
        output_dir_(param<std::string>(pnh, "output_dir", "coexplore_map")),
        depth_scale_(param(pnh, "depth_scale", 0.001)),
        tf_timeout_(param(pnh, "tf_timeout", 0.5)),
        map_wait_(param(pnh, "map_wait", 1.0)),
        live_(config_param(pnh), param<std::string>(pnh, "objective", "oavi"),
              LiveOptions{param(pnh, "tracking_tolerance", 0.3), 1.0}),
        tf_(ros::Duration(30.0)),
        listener_(tf_) {
    if (!(tf_timeout_ >= 0) || !(map_wait_ >= 0)) {
      throw std::invalid_argument("~tf_timeout and ~map_wait must be >= 0 s");
    }
    const int queue_size = param(pnh, "queue_size", 50);
    if (queue_size < 1) throw std::invalid_argument(pnh.resolveName("queue_size") + " must be >= 1");
    const auto queue = static_cast<uint32_t>(queue_size);
    human_ = std::make_unique<CameraStream>(nh_, "human", queue);
    robot_ = std::make_unique<CameraStream>(nh_, "robot", queue);
    human_->sync.registerCallback(boost::bind(&ExplorerNode::on_human, this, boost::placeholders::_1, boost::placeholders::_2));
    robot_->sync.registerCallback(boost::bind(&ExplorerNode::on_robot, this, boost::placeholders::_1, boost::placeholders::_2));
    odometry_ = nh_.subscribe("robot/odometry", queue, &ExplorerNode::on_odometry, this);
    plan_pub_ = nh_.advertise<nav_msgs::Path>("plan", 5);
    trajectory_pub_ = nh_.advertise<trajectory_msgs::MultiDOFJointTrajectory>("plan_trajectory", queue);
    candidates_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("candidates", 5);
    occupied_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("occupied_cells", 2);
    roi_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("roi_cells", 2, /*latch=*/true);
    stats_pub_ = nh_.advertise<std_msgs::String>("stats", queue);
    save_srv_ = nh_.advertiseService("save_map", &ExplorerNode::on_save, this);
    reset_srv_ = nh_.advertiseService("reset", &ExplorerNode::on_reset, this);
    wait_timer_ = nh_.createWallTimer(ros::WallDuration(0.05), &ExplorerNode::on_wait_timer, this);
    const GridGeometry& g = live_.explorer().map().geometry();
    ROS_INFO("coexplore_node: objective %s, world frame %s, %dx%dx%d cells of %.3g m",
             std::string(live_.explorer().objective().name()).c_str(), world_frame_.c_str(), g.dims().x(),
             g.dims().y(), g.dims().z(), g.resolution());
  }

 private:
  // world <- frame at the image's stamp, waiting up to tf_timeout of wall time
  // (simulated time may stand still while the simulator waits for us).
  std::optional<Eigen::Isometry3d> lookup(const std::string& frame, const ros::Time& t) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(tf_timeout_);
    while (!frame.empty() && ros::ok()) {
      if (const auto tf = transform_at(tf_, world_frame_, frame, t)) {
        try {
          return isometry(tf->transform);
        } catch (const std::invalid_argument& e) {
          ROS_WARN_THROTTLE(5.0, "coexplore_node: transform %s <- %s: %s", world_frame_.c_str(), frame.c_str(), e.what());
          return std::nullopt;
        }
      }
      if (ros::WallTime::now() >= deadline) break;
      ros::WallDuration(0.001).sleep();
    }
    return std::nullopt;
  }

  std::optional<DepthFrame> frame(CameraStream& s, LiveStream which, const ImagePtr& image, const InfoPtr& info) {
    const char* name = which == LiveStream::kHuman ? "human" : "robot";
    const double t = seconds(image->header.stamp);
    const std::optional<Eigen::Isometry3d> pose = lookup(image->header.frame_id, image->header.stamp);
    if (!pose) {
      live_.frame_dropped(which, t, DropReason::kNoPose);
      if (!s.warned) {
        ROS_WARN("coexplore_node: %s frame at t = %.3f s dropped: no transform %s <- '%s' within %.2f s (further "
                 "drops are counted in stats)",
                 name, t, world_frame_.c_str(), image->header.frame_id.c_str(), tf_timeout_);
        s.warned = true;
      }
      return std::nullopt;
    }
    const SensorConfig& sensor =
        which == LiveStream::kHuman ? live_.explorer().config().map.human : live_.explorer().config().map.robot;
    try {
      return frame_from_messages(*image, *info, *pose, sensor.camera, depth_scale_);
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(5.0, "coexplore_node: %s frame at t = %.3f s rejected: %s", name, t, e.what());
      live_.frame_dropped(which, t, DropReason::kBadMessage);
      return std::nullopt;
    }
  }

  void report(const FrameResult& r, const char* name, double t) {
    if (r.fate == FrameFate::kRejected) {
      ROS_WARN_THROTTLE(5.0, "coexplore_node: %s frame at t = %.3f s rejected: %s", name, t, r.error.c_str());
    }
  }

  void on_human(const ImagePtr& image, const InfoPtr& info) {
    const std::optional<DepthFrame> f = frame(*human_, LiveStream::kHuman, image, info);
    if (!f) return;
    const FrameResult r = live_.human_view(*f);
    report(r, "human", f->t);
    if (r.fate != FrameFate::kFused) return;
    ROS_INFO("coexplore_node: human view at t = %.3f s marked %ld ROI cells", f->t, static_cast<long>(r.report.roi_marked));
    roi_pub_.publish(cloud_from_points(roi_cell_centres(live_.explorer().map()), world_frame_, image->header.stamp));
    publish_stats(f->t);
    try_plan(false);
  }

  void on_robot(const ImagePtr& image, const InfoPtr& info) {
    last_robot_frame_ = ros::WallTime::now();
    const std::optional<DepthFrame> f = frame(*robot_, LiveStream::kRobot, image, info);
    if (f) report(live_.robot_frame(*f), "robot", f->t);
    if (f) publish_stats(f->t);
    last_robot_frame_ = ros::WallTime::now();
    try_plan(false);
  }

  void on_odometry(const nav_msgs::OdometryConstPtr& msg) {
    try {
      live_.odometry(seconds(msg->header.stamp), state_from_odometry(*msg));
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(5.0, "coexplore_node: odometry ignored: %s", e.what());
      return;
    }
    try_plan(false);
  }

  // A due plan waits for the robot stream; once no robot frame has come for
  // map_wait (wall time: the camera stopped), it plans on the map it has. A
  // backlog of frames being fused never counts as a stop.
  void on_wait_timer(const ros::WallTimerEvent&) {
    if (!live_.plan_pending()) return;
    const ros::WallTime now = ros::WallTime::now();
    if (now - pending_since_ >= ros::WallDuration(map_wait_) && now - last_robot_frame_ >= ros::WallDuration(map_wait_)) {
      try_plan(true);
    }
  }

  void try_plan(bool force) {
    const bool was_pending = live_.plan_pending();
    std::optional<Plan> plan;
    try {
      plan = live_.plan_if_due(force);
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(5.0, "coexplore_node: planning failed: %s", e.what());
    }
    if (live_.plan_pending() && !was_pending) pending_since_ = ros::WallTime::now();
    if (!plan) return;
    if (force) ROS_WARN_THROTTLE(10.0, "coexplore_node: planned at t = %.3f s without the latest robot frame", plan->t);
    publish_plan(*plan);
  }

  void publish_plan(const Plan& plan) {
    const ros::Time t = stamp(plan.t);
    trajectory_pub_.publish(trajectory_from_plan(plan, world_frame_, "base_link"));
    plan_pub_.publish(path_from_plan(plan, world_frame_));
    candidates_pub_.publish(candidate_markers(plan.result, world_frame_, t));
    const OccupancyGrid& map = live_.explorer().map();
    if (occupied_pub_.getNumSubscribers() > 0) occupied_pub_.publish(cloud_from_points(occupied_cell_centres(map), world_frame_, t));
    roi_pub_.publish(cloud_from_points(roi_cell_centres(map), world_frame_, t));
    publish_stats(plan.t);
  }

  void publish_stats(double t) {
    if (const std::optional<nlohmann::json> j = live_.stats_if_due(t)) {
      std_msgs::String msg;
      msg.data = j->dump();
      stats_pub_.publish(msg);
    }
  }

  bool on_save(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    try {
      live_.save(output_dir_);
      res.success = true;
      res.message = "wrote map.bt, cells.ply and stats.json to " + output_dir_;
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
    }
    ROS_INFO("coexplore_node: save_map: %s", res.message.c_str());
    return true;
  }

  bool on_reset(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    live_.reset();
    ROS_INFO("coexplore_node: reset: empty map, no ROI");
    roi_pub_.publish(cloud_from_points({}, world_frame_, ros::Time()));
    return true;
  }

  ros::NodeHandle nh_;
  const std::string world_frame_, output_dir_;
  const double depth_scale_, tf_timeout_, map_wait_;
  LiveExplorer live_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::unique_ptr<CameraStream> human_, robot_;
  ros::Subscriber odometry_;
  ros::Publisher plan_pub_, trajectory_pub_, candidates_pub_, occupied_pub_, roi_pub_, stats_pub_;
  ros::ServiceServer save_srv_, reset_srv_;
  ros::WallTimer wait_timer_;
  ros::WallTime pending_since_, last_robot_frame_;
};

}  // namespace
}  // namespace coexplore::ros1

int main(int argc, char** argv) {
  ros::init(argc, argv, "coexplore_node");
  try {
    coexplore::ros1::ExplorerNode node{ros::NodeHandle(), ros::NodeHandle("~")};
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("coexplore_node: %s", e.what());
    return 1;
  }
  return 0;
}
