#include "coexplore/ros/bag_frames.h"

#include <fmt/format.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>

#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "coexplore/ros/conversions.h"

namespace coexplore::ros1 {

struct BagFrames::Bag {
  rosbag::Bag bag;
  std::vector<rosbag::MessageInstance> images;         // of each entry
  std::vector<sensor_msgs::CameraInfoConstPtr> infos;  // of each entry
};

namespace {

std::string rooted(const std::string& topic) { return topic.empty() || topic[0] == '/' ? topic : "/" + topic; }

// Unmatched images or infos kept per stream while waiting for their partner:
// a pair is recorded a few messages apart at most.
constexpr size_t kMaxUnmatched = 16;

// An image waiting for its camera info, and where it lies in the bag.
struct PendingImage {
  sensor_msgs::ImageConstPtr msg;
  rosbag::MessageInstance where;
  int number;
};

// One camera stream: images and infos by stamp until they pair up.
struct Pairing {
  LiveStream stream;
  const DepthCamera* camera;
  BagReport::Stream* counts;
  int images_seen = 0;
  std::map<ros::Time, PendingImage> images;
  std::map<ros::Time, sensor_msgs::CameraInfoConstPtr> infos;
};

template <typename Map>
void bound(Map& m, int64_t& unmatched) {
  while (m.size() > kMaxUnmatched) {
    m.erase(m.begin());
    ++unmatched;
  }
}

Eigen::Isometry3d pose_of(const BagFrames::Entry& e) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = e.orientation.toRotationMatrix();
  pose.translation() = e.position;
  return pose;
}

}  // namespace

std::string camera_info_topic(const std::string& image_topic) {
  const std::string t = rooted(image_topic);
  const size_t slash = t.find_last_of('/');
  return t.substr(0, slash + 1) + "camera_info";
}

BagFrames::BagFrames(const std::filesystem::path& path, const BagTopics& topics, const MapConfig& sensors)
    : path_(path), topics_(topics), bag_(std::make_unique<Bag>()) {
  try {
    bag_->bag.open(path.string(), rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a readable ROS 1 bag ({})", path.string(), e.what()));
  }
  int64_t bad_tf = 0;
  Pairing human{LiveStream::kHuman, &sensors.human.camera, &report_.human_stream, 0, {}, {}};
  Pairing robot{LiveStream::kRobot, &sensors.robot.camera, &report_.robot_stream, 0, {}, {}};
  // The pair of (image, camera info) at `stamp`: indexed when it has a pose and converts.
  auto emit = [&](Pairing& p, tf2::BufferCore& tf, const ros::Time& stamp) {
    const PendingImage image = p.images.at(stamp);
    const sensor_msgs::CameraInfoConstPtr info = p.infos.at(stamp);
    p.images.erase(stamp);
    p.infos.erase(stamp);
    const std::optional<geometry_msgs::TransformStamped> pose =
        transform_at(tf, topics.world_frame, image.msg->header.frame_id, stamp);
    if (!pose) {
      ++p.counts->dropped_no_pose;
      return;
    }
    std::optional<DepthFrame> frame;
    try {
      frame.emplace(frame_from_messages(*image.msg, *info, isometry(pose->transform), *p.camera, topics.depth_scale));
    } catch (const std::invalid_argument&) {
      ++p.counts->bad;
      return;
    }
    const geometry_msgs::Quaternion& q = pose->transform.rotation;
    frames_.push_back({p.stream, frame->t, frame->world_from_camera.translation(),
                       Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized(), frame->camera, image.number});
    bag_->images.push_back(image.where);
    bag_->infos.push_back(info);
    ++p.counts->frames;
  };
  try {
    // Pass 1: every transform, so that a frame finds its pose even when the
    // transform was recorded just after the image. The cache spans the bag.
    rosbag::View tf_view(bag_->bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
    const ros::Duration span = tf_view.size() > 0 ? tf_view.getEndTime() - tf_view.getBeginTime() : ros::Duration(0);
    tf2::BufferCore tf(span + ros::Duration(3600.0));
    for (const rosbag::MessageInstance& m : tf_view) {
      const auto msg = m.instantiate<tf2_msgs::TFMessage>();
      if (!msg) {
        ++bad_tf;
        continue;
      }
      for (const auto& t : msg->transforms) tf.setTransform(t, "bag", m.getTopic() == "/tf_static");
    }
    // Pass 2: the image / camera info pairs, in the bag's order.
    const std::map<std::string, Pairing*> image_topics = {{rooted(topics.human), &human},
                                                          {rooted(topics.robot), &robot}};
    const std::map<std::string, Pairing*> info_topics = {{camera_info_topic(topics.human), &human},
                                                         {camera_info_topic(topics.robot), &robot}};
    std::vector<std::string> wanted;
    for (const auto& [t, p] : image_topics) wanted.push_back(t);
    for (const auto& [t, p] : info_topics) wanted.push_back(t);
    // One half of a pair, kept by stamp until its partner comes (a repeated
    // stamp keeps the newer message).
    auto keep = [&](Pairing& p, auto& mine, const auto& partners, const ros::Time& stamp, auto value) {
      p.counts->unmatched += static_cast<int64_t>(mine.erase(stamp));
      mine.emplace(stamp, std::move(value));
      if (partners.count(stamp)) emit(p, tf, stamp);
      bound(mine, p.counts->unmatched);
    };
    for (const rosbag::MessageInstance& m : rosbag::View(bag_->bag, rosbag::TopicQuery(wanted))) {
      if (const auto it = image_topics.find(m.getTopic()); it != image_topics.end()) {
        Pairing& p = *it->second;
        if (const auto msg = m.instantiate<sensor_msgs::Image>()) {
          keep(p, p.images, p.infos, msg->header.stamp, PendingImage{msg, m, ++p.images_seen});
        } else {
          ++p.counts->bad;
        }
      } else if (const auto jt = info_topics.find(m.getTopic()); jt != info_topics.end()) {
        Pairing& p = *jt->second;
        if (const auto msg = m.instantiate<sensor_msgs::CameraInfo>()) {
          keep(p, p.infos, p.images, msg->header.stamp, msg);
        } else {
          ++p.counts->bad;
        }
      }
    }
  } catch (const std::exception& e) {
    // rosbag's and roscpp's errors for a bag that is cut short or corrupt.
    throw std::runtime_error(fmt::format("{}: cannot read the bag ({})", path.string(), e.what()));
  }
  for (Pairing* p : {&human, &robot}) p->counts->unmatched += static_cast<int64_t>(p->images.size() + p->infos.size());
  const BagReport::Stream &h = report_.human_stream, &r = report_.robot_stream;
  report_.human = h.frames;
  report_.robot = r.frames;
  report_.dropped_no_pose = h.dropped_no_pose + r.dropped_no_pose;
  report_.unmatched = h.unmatched + r.unmatched;
  report_.bad = h.bad + r.bad + bad_tf;
}

BagFrames::~BagFrames() = default;

std::vector<std::pair<std::string, std::string>> BagFrames::topics() const {
  std::set<std::pair<std::string, std::string>> seen;
  rosbag::View all(bag_->bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) seen.emplace(c->topic, c->datatype);
  return {seen.begin(), seen.end()};
}

DepthFrame BagFrames::load(size_t i) const {
  const Entry& e = frames_.at(i);
  try {
    const auto image = bag_->images[i].instantiate<sensor_msgs::Image>();
    if (!image) throw std::runtime_error("not an image");
    return frame_from_messages(*image, *bag_->infos[i], pose_of(e), e.camera, topics_.depth_scale);
  } catch (const std::exception& err) {
    throw std::runtime_error(fmt::format("{}: image {} of {} (t = {}) no longer reads: {}", path_.string(), e.number,
                                         rooted(e.stream == LiveStream::kHuman ? topics_.human : topics_.robot), e.t,
                                         err.what()));
  }
}

BagReport for_each_bag_frame(const std::filesystem::path& bag, const BagTopics& topics, const MapConfig& sensors,
                             const std::function<void(LiveStream, const DepthFrame&)>& visit) {
  const BagFrames frames(bag, topics, sensors);
  for (size_t i = 0; i < frames.frames().size(); ++i) visit(frames.frames()[i].stream, frames.load(i));
  return frames.report();
}

}  // namespace coexplore::ros1
