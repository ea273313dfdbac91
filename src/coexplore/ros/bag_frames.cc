#include "coexplore/ros/bag_frames.h"

#include <fmt/format.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>

#include <map>
#include <optional>
#include <stdexcept>

#include "coexplore/ros/conversions.h"

namespace coexplore::ros1 {
namespace {

std::string rooted(const std::string& topic) { return topic.empty() || topic[0] == '/' ? topic : "/" + topic; }

// Unmatched images or infos kept per stream while waiting for their partner:
// a pair is recorded a few messages apart at most.
constexpr size_t kMaxUnmatched = 16;

// One camera stream: images and infos by stamp until they pair up.
struct Pairing {
  LiveStream stream;
  const DepthCamera* camera;
  std::map<ros::Time, sensor_msgs::ImageConstPtr> images;
  std::map<ros::Time, sensor_msgs::CameraInfoConstPtr> infos;
};

template <typename Map>
void bound(Map& m, int64_t& unmatched) {
  while (m.size() > kMaxUnmatched) {
    m.erase(m.begin());
    ++unmatched;
  }
}

}  // namespace

std::string camera_info_topic(const std::string& image_topic) {
  const std::string t = rooted(image_topic);
  const size_t slash = t.find_last_of('/');
  return t.substr(0, slash + 1) + "camera_info";
}

BagReport for_each_bag_frame(const std::filesystem::path& path, const BagTopics& topics, const MapConfig& sensors,
                             const std::function<void(LiveStream, const DepthFrame&)>& visit) {
  rosbag::Bag bag;
  try {
    bag.open(path.string(), rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a readable ROS 1 bag ({})", path.string(), e.what()));
  }
  BagReport report;
  // Pass 1: every transform, so that a frame finds its pose even when the
  // transform was recorded just after the image. The cache spans the bag.
  rosbag::View tf_view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
  const ros::Duration span = tf_view.size() > 0 ? tf_view.getEndTime() - tf_view.getBeginTime() : ros::Duration(0);
  tf2::BufferCore tf(span + ros::Duration(3600.0));
  for (const rosbag::MessageInstance& m : tf_view) {
    const auto msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) {
      ++report.bad;
      continue;
    }
    for (const auto& t : msg->transforms) tf.setTransform(t, "bag", m.getTopic() == "/tf_static");
  }
  // Pass 2: the image / camera info pairs, in the bag's order.
  Pairing human{LiveStream::kHuman, &sensors.human.camera, {}, {}};
  Pairing robot{LiveStream::kRobot, &sensors.robot.camera, {}, {}};
  const std::map<std::string, Pairing*> image_topics = {{rooted(topics.human), &human}, {rooted(topics.robot), &robot}};
  const std::map<std::string, Pairing*> info_topics = {{camera_info_topic(topics.human), &human},
                                                       {camera_info_topic(topics.robot), &robot}};
  std::vector<std::string> wanted;
  for (const auto& [t, p] : image_topics) wanted.push_back(t);
  for (const auto& [t, p] : info_topics) wanted.push_back(t);
  auto emit = [&](Pairing& p, const ros::Time& stamp) {
    const sensor_msgs::ImageConstPtr image = p.images.at(stamp);
    const sensor_msgs::CameraInfoConstPtr info = p.infos.at(stamp);
    p.images.erase(stamp);
    p.infos.erase(stamp);
    const std::optional<geometry_msgs::TransformStamped> pose =
        transform_at(tf, topics.world_frame, image->header.frame_id, stamp);
    if (!pose) {
      ++report.dropped_no_pose;
      return;
    }
    std::optional<DepthFrame> frame;
    try {
      frame.emplace(frame_from_messages(*image, *info, isometry(pose->transform), *p.camera, topics.depth_scale));
    } catch (const std::invalid_argument&) {
      ++report.bad;
      return;
    }
    ++(p.stream == LiveStream::kHuman ? report.human : report.robot);
    visit(p.stream, *frame);
  };
  // A message of one half of a pair: kept by stamp, emitted with its partner.
  auto add = [&](auto msg, auto& mine, const auto& partners, Pairing& p) {
    if (!msg) {
      ++report.bad;
      return;
    }
    mine[msg->header.stamp] = msg;
    if (partners.count(msg->header.stamp)) emit(p, msg->header.stamp);
    bound(mine, report.unmatched);
  };
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(wanted))) {
    if (const auto it = image_topics.find(m.getTopic()); it != image_topics.end()) {
      add(m.instantiate<sensor_msgs::Image>(), it->second->images, it->second->infos, *it->second);
    } else if (const auto jt = info_topics.find(m.getTopic()); jt != info_topics.end()) {
      add(m.instantiate<sensor_msgs::CameraInfo>(), jt->second->infos, jt->second->images, *jt->second);
    }
  }
  report.unmatched += static_cast<int64_t>(human.images.size() + human.infos.size() + robot.images.size() +
                                           robot.infos.size());
  return report;
}

}  // namespace coexplore::ros1
