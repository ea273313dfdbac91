#include "coexplore/ros/bag_frames.h"

#include <fmt/format.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <map>
#include <optional>
#include <stdexcept>

#include "coexplore/base/parse_util.h"
#include "coexplore/ros/bag_check.h"
#include "coexplore/ros/conversions.h"

namespace coexplore::ros1 {
namespace {

using io_detail::escape_control;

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

namespace {

// Walks a serialised message checking that every length fits the bytes after
// it: ROS resizes a vector or string to the length a message states before it
// reads the bytes, so a corrupt length of 4 GB would be allocated first.
class LayoutCheck {
 public:
  LayoutCheck(const uint8_t* p, size_t n) : p_(p), left_(n) {}
  void skip(uint64_t bytes) {
    if (bytes > left_) ok_ = false;
    if (!ok_) return;
    p_ += bytes;
    left_ -= bytes;
  }
  uint32_t u32() {
    uint32_t v = 0;
    if (left_ >= 4) std::memcpy(&v, p_, 4);
    skip(4);
    return ok_ ? v : 0;
  }
  // A length-prefixed array (a string: items of 1 byte).
  void array(uint64_t item) { skip(u32() * item); }
  void header() {
    skip(12);  // seq, stamp
    array(1);  // frame_id
  }
  bool ok() const { return ok_; }

 private:
  const uint8_t* p_;
  uint64_t left_;
  bool ok_ = true;
};

// The layouts of the three messages read (their .msg definitions, in order).
bool image_fits(LayoutCheck& c) {
  c.header();
  c.skip(8);  // height, width
  c.array(1);  // encoding
  c.skip(5);  // is_bigendian, step
  c.array(1);  // data
  return c.ok();
}
bool info_fits(LayoutCheck& c) {
  c.header();
  c.skip(8);                 // height, width
  c.array(1);                // distortion_model
  c.array(8);                // D
  c.skip(8 * (9 + 9 + 12));  // K, R, P
  c.skip(8 + 17);            // binning, roi
  return c.ok();
}
bool tf_fits(LayoutCheck& c) {
  const uint32_t n = c.u32();
  for (uint32_t i = 0; i < n && c.ok(); ++i) {  // each transform takes at least 72 bytes: ends within the message
    c.header();
    c.array(1);   // child_frame_id
    c.skip(56);   // translation, rotation
  }
  return c.ok();
}

// The message `m` as a Msg, or null when it is of another type or its bytes
// do not hold one (a length beyond the message, a short read). The record
// itself lies within its chunk (check_bag_structure).
template <typename Msg>
boost::shared_ptr<Msg> read_message(const rosbag::MessageInstance& m, bool (*fits)(LayoutCheck&)) {
  if (!m.isType<Msg>()) return nullptr;
  try {
    const uint32_t size = m.size();
    std::vector<uint8_t> bytes(size);
    ros::serialization::OStream out(bytes.data(), size);
    m.write(out);
    LayoutCheck check(bytes.data(), size);
    if (!fits(check)) return nullptr;
    auto msg = boost::make_shared<Msg>();
    ros::serialization::IStream in(bytes.data(), size);
    ros::serialization::deserialize(in, *msg);
    return msg;
  } catch (const ros::Exception&) {
    return nullptr;
  }
}

// An exception of the visitor, carried through the bag's error handling unchanged.
struct VisitorError {
  std::exception_ptr error;
};

BagReport read_bag(rosbag::Bag& bag, const BagTopics& topics, const MapConfig& sensors,
                   const std::function<void(LiveStream, const DepthFrame&)>& visit) {
  BagReport report;
  // Pass 1: every transform, so that a frame finds its pose even when the
  // transform was recorded just after the image. The cache spans the bag
  // (bounded: a ros::Duration holds 2^31 s).
  rosbag::View tf_view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
  const double span = tf_view.size() > 0 ? seconds(tf_view.getEndTime()) - seconds(tf_view.getBeginTime()) : 0.0;
  tf2::BufferCore tf(ros::Duration(std::min(span + 3600.0, 2.0e9)));
  for (const rosbag::MessageInstance& m : tf_view) {
    const auto msg = read_message<tf2_msgs::TFMessage>(m, tf_fits);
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
    try {
      visit(p.stream, *frame);
    } catch (...) {
      throw VisitorError{std::current_exception()};
    }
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
      add(read_message<sensor_msgs::Image>(m, image_fits), it->second->images, it->second->infos,
          *it->second);
    } else if (const auto jt = info_topics.find(m.getTopic()); jt != info_topics.end()) {
      add(read_message<sensor_msgs::CameraInfo>(m, info_fits), jt->second->infos, jt->second->images,
          *jt->second);
    }
  }
  report.unmatched += static_cast<int64_t>(human.images.size() + human.infos.size() + robot.images.size() +
                                           robot.infos.size());
  return report;
}

}  // namespace

BagReport for_each_bag_frame(const std::filesystem::path& path, const BagTopics& topics, const MapConfig& sensors,
                             const std::function<void(LiveStream, const DepthFrame&)>& visit) {
  // rosbag would wait for ever on a pipe and read a device without end.
  if (const std::string problem = io_detail::file_problem(path); !problem.empty()) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), problem));
  }
  check_bag_structure(path);
  rosbag::Bag bag;
  try {
    bag.open(path.string(), rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a readable ROS 1 bag ({})", path.string(), escape_control(e.what())));
  }
  try {
    return read_bag(bag, topics, sensors, visit);
  } catch (const VisitorError& v) {
    std::rethrow_exception(v.error);
  } catch (const std::exception& e) {  // rosbag's: a chunk or index that does not read
    throw std::runtime_error(fmt::format("{}: corrupt ROS 1 bag ({})", path.string(), escape_control(e.what())));
  }
}

}  // namespace coexplore::ros1
