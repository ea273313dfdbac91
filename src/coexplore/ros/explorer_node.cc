// coexplore_node: the exploration engine as a ROS 1 node. Only the wiring
// lives here (parameters, topics, tf2, services); messages are converted by
// conversions.h and every decision is LiveExplorer's, so a ROS 2 node is this
// file rewritten. Topics and parameters: README.md, section "ROS".
#include <fmt/format.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/Empty.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <filesystem>
#include <optional>

#include "coexplore/ros/camera_info_buffer.h"
#include "coexplore/ros/conversions.h"
#include "coexplore/ros/node_params.h"
#include "coexplore/ros/live_explorer.h"

namespace coexplore::ros1 {
namespace {

using ImagePtr = sensor_msgs::ImageConstPtr;

// One camera stream: its images, and its camera_info on a queue of its own,
// which the image callback serves while it waits for an image's camera_info
// (the two topics arrive in either order, and some publishers send none).
struct CameraStream {
  CameraStream(LiveStream which, std::string name) : which(which), name(std::move(name)) {}
  const LiveStream which;
  const std::string name;  // "human" or "robot"
  ros::Subscriber image_sub, info_sub;
  ros::CallbackQueue info_queue;
  CameraInfoBuffer infos;
  int64_t images = 0;
  bool warned_pose = false, stamps_differ = false, warned_no_info = false, described = false, told_deferred = false;
};

// The LiveExplorer of the ~config file (as `coexplore replay` reads it) and ~objective.
LiveExplorer make_live(const ros::NodeHandle& pnh) {
  const ReplayConfig config = replay_config_param(pnh);
  LiveOptions options;
  options.tracking_tolerance_m = param(pnh, "tracking_tolerance", options.tracking_tolerance_m);
  options.max_deferred_frames = param(pnh, "max_deferred_frames", options.max_deferred_frames);
  return LiveExplorer(config.engine, param<std::string>(pnh, "objective", config.objective), options);
}

class ExplorerNode {
 public:
  ExplorerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh),
        world_frame_(tf2_frame_id(param<std::string>(pnh, "world_frame", "map"))),
        output_dir_(std::filesystem::absolute(param<std::string>(pnh, "output_dir", "coexplore_map")).string()),
        depth_scale_(param(pnh, "depth_scale", 0.001)),
        tf_timeout_(param(pnh, "tf_timeout", 0.5)),
        map_wait_(param(pnh, "map_wait", 1.0)),
        idle_warning_(param(pnh, "idle_warning", 10.0)),
        live_(make_live(pnh)),
        tf_(ros::Duration(30.0)),
        listener_(tf_) {
    if (!(tf_timeout_ >= 0) || !(map_wait_ >= 0) || !(idle_warning_ >= 0)) {
      throw std::invalid_argument("~tf_timeout, ~map_wait and ~idle_warning must be >= 0 s");
    }
    const int queue_size = param(pnh, "queue_size", 50);
    if (queue_size < 1) throw std::invalid_argument(pnh.resolveName("queue_size") + " must be >= 1");
    const auto queue = static_cast<uint32_t>(queue_size);
    for (CameraStream* s : {&human_, &robot_}) {
      s->image_sub = nh_.subscribe<sensor_msgs::Image>(s->name + "/depth", queue,
                                                       [this, s](const ImagePtr& image) { on_image(*s, image); });
      auto info = ros::SubscribeOptions::create<sensor_msgs::CameraInfo>(
          s->name + "/camera_info", queue, [s](const sensor_msgs::CameraInfoConstPtr& m) { s->infos.add(m); },
          ros::VoidPtr(), &s->info_queue);
      s->info_sub = nh_.subscribe(info);
    }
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
    if (idle_warning_ > 0) {
      idle_timer_ = nh_.createWallTimer(ros::WallDuration(idle_warning_), &ExplorerNode::on_idle_timer, this);
    }
    const GridGeometry& g = live_.explorer().map().geometry();
    ROS_INFO("coexplore_node: objective %s, world frame %s, %dx%dx%d cells of %.3g m; reads %s, %s (with their "
             "camera_info) and %s; save_map writes to %s",
             std::string(live_.explorer().objective().name()).c_str(), world_frame_.c_str(), g.dims().x(),
             g.dims().y(), g.dims().z(), g.resolution(), human_.image_sub.getTopic().c_str(),
             robot_.image_sub.getTopic().c_str(), odometry_.getTopic().c_str(), output_dir_.c_str());
  }

 private:
  // world <- frame at the image's stamp, waiting until `deadline` (wall time:
  // simulated time may stand still while the simulator waits for us).
  std::optional<Eigen::Isometry3d> lookup(const std::string& frame, const ros::Time& t, ros::WallTime deadline) {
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

  // The image's camera: its own camera_info, else (stamps that never match)
  // the newest one, else (none on the topic) the configured camera. It waits
  // for the image's own while one may be on its way: until `deadline`, once
  // any has come and until the stamps are seen not to match, or at the start
  // while the topic has a publisher.
  DepthCamera camera_for(CameraStream& s, const ros::Time& stamp, ros::WallTime deadline, const DepthCamera& configured) {
    for (;;) {
      if (const auto info = s.infos.at(stamp)) return camera_from_info(*info, configured);
      const bool may_come = s.infos.empty() ? s.info_sub.getNumPublishers() > 0 : !s.stamps_differ;
      if (!may_come || ros::WallTime::now() >= deadline || !ros::ok()) break;
      s.info_queue.callAvailable(ros::WallDuration(0.002));
    }
    if (const auto latest = s.infos.latest()) {
      if (!s.stamps_differ) {
        ROS_WARN("coexplore_node: no camera_info stamped %.6f s as the %s image: using the newest one (stamped "
                 "%.6f s) for this and later images whose own has not come",
                 seconds(stamp), s.name.c_str(), seconds(latest->header.stamp));
        s.stamps_differ = true;
      }
      return camera_from_info(*latest, configured);
    }
    if (!s.warned_no_info) {
      const Intrinsics& k = configured.intrinsics();
      ROS_WARN("coexplore_node: no camera_info on %s: using the configured %s camera (%dx%d, fx %.6g, fy %.6g, cx "
               "%.6g, cy %.6g)",
               s.info_sub.getTopic().c_str(), s.name.c_str(), k.width, k.height, k.fx, k.fy, k.cx, k.cy);
      s.warned_no_info = true;
    }
    return configured;
  }

  // The engine's frame of an image, or nullopt (dropped, counted, warned about).
  std::optional<DepthFrame> frame(CameraStream& s, const ImagePtr& image) {
    s.info_queue.callAvailable();
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(tf_timeout_);
    const double t = seconds(image->header.stamp);
    const std::string frame_id = tf2_frame_id(image->header.frame_id);
    const std::optional<Eigen::Isometry3d> pose = lookup(frame_id, image->header.stamp, deadline);
    if (!pose) {
      live_.frame_dropped(s.which, t, DropReason::kNoPose);
      if (!s.warned_pose) {
        ROS_WARN("coexplore_node: %s frame at t = %.3f s dropped: no transform %s <- '%s' within %.2f s (further "
                 "drops are counted in stats)",
                 s.name.c_str(), t, world_frame_.c_str(), frame_id.c_str(), tf_timeout_);
        s.warned_pose = true;
      }
      return std::nullopt;
    }
    const SensorConfig& sensor =
        s.which == LiveStream::kHuman ? live_.explorer().config().map.human : live_.explorer().config().map.robot;
    try {
      DepthFrame f = frame_from_image(*image, camera_for(s, image->header.stamp, deadline, sensor.camera), *pose,
                                      depth_scale_);
      if (!s.described) describe(s, *image, f);
      return f;
    } catch (const std::exception& e) {
      ROS_WARN_THROTTLE(5.0, "coexplore_node: %s frame at t = %.3f s rejected: %s", s.name.c_str(), t, e.what());
      live_.frame_dropped(s.which, t, DropReason::kBadMessage);
      return std::nullopt;
    }
  }

  // What the first frame of a stream became, for whoever wonders why the map looks as it does.
  void describe(CameraStream& s, const sensor_msgs::Image& image, const DepthFrame& f) {
    std::vector<float> depths;
    for (const float z : f.depth.depth)
      if (z > 0) depths.push_back(z);
    std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2), depths.end());
    const Intrinsics& k = f.camera.intrinsics();
    const std::string units = image.encoding == "32FC1" ? "metres" : fmt::format("units of {} m (~depth_scale)", depth_scale_);
    ROS_INFO("coexplore_node: first %s frame: %ux%u %s in %s, frame '%s' at (%.2f, %.2f, %.2f), fx %.6g; %zu of %zu "
             "pixels have a return, median depth %.3g m (max range %.3g m)",
             s.name.c_str(), image.width, image.height, image.encoding.c_str(), units.c_str(),
             image.header.frame_id.c_str(), f.world_from_camera.translation().x(), f.world_from_camera.translation().y(),
             f.world_from_camera.translation().z(), k.fx, depths.size(), f.depth.depth.size(),
             depths.empty() ? 0.0 : depths[depths.size() / 2], f.camera.max_range());
    if (!depths.empty() && depths[depths.size() / 2] > f.camera.max_range() && image.encoding != "32FC1") {
      ROS_WARN("coexplore_node: most of the first %s frame's returns lie beyond its max range: is ~depth_scale (%g m "
               "per unit) the image's unit? (TUM's PNGs: 0.0002)",
               s.name.c_str(), depth_scale_);
    }
    s.described = true;
  }

  void on_image(CameraStream& s, const ImagePtr& image) {
    ++s.images;
    if (s.which == LiveStream::kRobot) last_robot_frame_ = ros::WallTime::now();
    const std::optional<DepthFrame> f = frame(s, image);
    if (s.which == LiveStream::kHuman) {
      if (f) on_human(*f, image->header.stamp);
      return;
    }
    if (f) report(live_.robot_frame(*f), s, f->t);
    if (f) publish_stats(f->t);
    last_robot_frame_ = ros::WallTime::now();
    try_plan(false);
  }

  void report(const FrameResult& r, CameraStream& s, double t) {
    if (r.fate == FrameFate::kRejected) {
      ROS_WARN_THROTTLE(5.0, "coexplore_node: %s frame at t = %.3f s rejected: %s", s.name.c_str(), t, r.error.c_str());
    } else if (r.fate == FrameFate::kDeferred && !s.told_deferred) {
      ROS_INFO("coexplore_node: robot frames wait for the first human view on %s (the newest %d are kept)",
               human_.image_sub.getTopic().c_str(), live_.options().max_deferred_frames);
      s.told_deferred = true;
    }
  }

  void on_human(const DepthFrame& f, const ros::Time& stamp) {
    const FrameResult r = live_.human_view(f);
    report(r, human_, f.t);
    if (r.fate != FrameFate::kFused) return;
    ROS_INFO("coexplore_node: human view at t = %.3f s marked %ld ROI cells", f.t, static_cast<long>(r.report.roi_marked));
    roi_pub_.publish(cloud_from_points(roi_cell_centres(live_.explorer().map()), world_frame_, stamp));
    publish_stats(f.t);
    try_plan(false);
  }

  void on_odometry(const nav_msgs::OdometryConstPtr& msg) {
    ++odometry_messages_;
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

  // With no plan for idle_warning seconds, says what the node waits for and what it received.
  void on_idle_timer(const ros::WallTimerEvent&) {
    if (plans_published_ != plans_at_idle_check_) {
      plans_at_idle_check_ = plans_published_;
      return;
    }
    const std::string waiting = live_.waiting_for();
    ROS_WARN("coexplore_node: no plan for %.0f s: %s; received %ld images on %s (%u publishers), %ld on %s (%u "
             "publishers), %ld odometry messages on %s (%u publishers)%s",
             idle_warning_, waiting.empty() ? "a plan is ready" : waiting.c_str(),
             static_cast<long>(human_.images), human_.image_sub.getTopic().c_str(), human_.image_sub.getNumPublishers(),
             static_cast<long>(robot_.images), robot_.image_sub.getTopic().c_str(), robot_.image_sub.getNumPublishers(),
             static_cast<long>(odometry_messages_), odometry_.getTopic().c_str(), odometry_.getNumPublishers(),
             elsewhere().c_str());
  }

  // "; <topic> is published, ..." for the image topics published in another
  // namespace than the node's while its own have no publisher.
  std::string elsewhere() const {
    ros::master::V_TopicInfo topics;
    if (!ros::master::getTopics(topics)) return "";
    std::vector<std::string> names;
    for (const auto& t : topics) names.push_back(t.name);
    std::string out;
    for (const CameraStream* s : {&human_, &robot_}) {
      if (s->image_sub.getNumPublishers() > 0) continue;
      for (const std::string& t : similar_topics(names, s->image_sub.getTopic(), s->name + "/depth")) {
        out += fmt::format("; {} is published: remap it to {} or start the node in its namespace", t,
                           s->image_sub.getTopic());
      }
    }
    return out;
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
    ++plans_published_;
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
  const double depth_scale_, tf_timeout_, map_wait_, idle_warning_;
  LiveExplorer live_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  CameraStream human_{LiveStream::kHuman, "human"}, robot_{LiveStream::kRobot, "robot"};
  ros::Subscriber odometry_;
  int64_t odometry_messages_ = 0, plans_published_ = 0, plans_at_idle_check_ = 0;
  ros::Publisher plan_pub_, trajectory_pub_, candidates_pub_, occupied_pub_, roi_pub_, stats_pub_;
  ros::ServiceServer save_srv_, reset_srv_;
  ros::WallTimer wait_timer_, idle_timer_;
  ros::WallTime pending_since_, last_robot_frame_;
};

}  // namespace
}  // namespace coexplore::ros1

int main(int argc, char** argv) {
  ros::init(argc, argv, "coexplore_node");
  const ros::NodeHandle nh;  // alive until main returns, so that a fatal error is still logged
  try {
    coexplore::ros1::ExplorerNode node{nh, ros::NodeHandle("~")};
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("coexplore_node: %s", e.what());
    return 1;
  }
  return 0;
}
