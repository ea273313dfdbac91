#include "coexplore/ros/bag_frames.h"

#include <fmt/format.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "coexplore/base/parse_util.h"
#include "coexplore/ros/bag_check.h"
#include "coexplore/ros/conversions.h"

namespace coexplore::ros1 {

struct BagFrames::Bag {
  rosbag::Bag bag;
  // The file as checked and indexed: rosbag reads chunks at the offsets it
  // indexed then, so a bag rewritten since is refused, never read unchecked.
  std::uintmax_t size = 0;
  std::filesystem::file_time_type modified;
  std::vector<rosbag::MessageInstance> images;         // of each entry
  std::vector<sensor_msgs::CameraInfoConstPtr> infos;  // of each entry
};

namespace {

using io_detail::escape_control;

// Unmatched images or infos kept per stream while waiting for their partner:
// a pair is recorded a few messages apart at most.
constexpr size_t kMaxUnmatched = 16;

// An image waiting for its camera info, and where it lies in the bag.
struct PendingImage {
  sensor_msgs::ImageConstPtr msg;
  rosbag::MessageInstance where;
  int64_t number;
};

// One camera stream: images and infos by stamp until they pair up.
struct Pairing {
  LiveStream stream;
  const DepthCamera* camera;
  BagReport::Stream* counts;
  int64_t images_seen = 0;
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

Eigen::Isometry3d pose_of(const BagFrames::Entry& e) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = e.orientation.toRotationMatrix();
  pose.translation() = e.position;
  return pose;
}

}  // namespace

std::string camera_info_topic(const std::string& image_topic) {
  const std::string t = rooted_topic(image_topic);
  const size_t slash = t.find_last_of('/');
  return t.substr(0, slash + 1) + "camera_info";
}

BagFrames::BagFrames(const std::filesystem::path& path, const BagTopics& topics, const MapConfig& sensors)
    : path_(path), topics_(topics), bag_(std::make_unique<Bag>()) {
  // rosbag would wait for ever on a pipe and read a device without end.
  if (const std::string problem = io_detail::file_problem(path); !problem.empty()) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), problem));
  }
  bag_->size = std::filesystem::file_size(path);
  bag_->modified = std::filesystem::last_write_time(path);
  check_bag_structure(path);
  try {
    bag_->bag.open(path.string(), rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a readable ROS 1 bag ({})", path.string(), escape_control(e.what())));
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
    // transform was recorded just after the image. The cache spans the bag
    // (bounded: a ros::Duration holds 2^31 s).
    rosbag::View tf_view(bag_->bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
    const double span = tf_view.size() > 0 ? seconds(tf_view.getEndTime()) - seconds(tf_view.getBeginTime()) : 0.0;
    tf2::BufferCore tf(ros::Duration(std::min(span + 3600.0, 2.0e9)));
    for (const rosbag::MessageInstance& m : tf_view) {
      const auto msg = read_message<tf2_msgs::TFMessage>(m, tf_fits);
      if (!msg) {
        ++bad_tf;
        continue;
      }
      for (const auto& t : msg->transforms) tf.setTransform(t, "bag", m.getTopic() == "/tf_static");
    }
    // Pass 2: the image / camera info pairs, in the bag's order.
    const std::map<std::string, Pairing*> image_topics = {{rooted_topic(topics.human), &human},
                                                          {rooted_topic(topics.robot), &robot}};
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
        if (const auto msg = read_message<sensor_msgs::Image>(m, image_fits)) {
          keep(p, p.images, p.infos, msg->header.stamp, PendingImage{msg, m, ++p.images_seen});
        } else {
          ++p.counts->bad;
        }
      } else if (const auto jt = info_topics.find(m.getTopic()); jt != info_topics.end()) {
        Pairing& p = *jt->second;
        if (const auto msg = read_message<sensor_msgs::CameraInfo>(m, info_fits)) {
          keep(p, p.infos, p.images, msg->header.stamp, msg);
        } else {
          ++p.counts->bad;
        }
      }
    }
  } catch (const std::exception& e) {
    // rosbag's and roscpp's errors for a chunk or index that does not read.
    throw std::runtime_error(fmt::format("{}: corrupt ROS 1 bag ({})", path.string(), escape_control(e.what())));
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
    std::error_code ec;
    if (std::filesystem::file_size(path_, ec) != bag_->size || std::filesystem::last_write_time(path_, ec) != bag_->modified) {
      throw std::runtime_error("the bag changed since it was indexed");
    }
    const auto image = read_message<sensor_msgs::Image>(bag_->images[i], image_fits);
    if (!image) throw std::runtime_error("not an image");
    return frame_from_messages(*image, *bag_->infos[i], pose_of(e), e.camera, topics_.depth_scale);
  } catch (const std::exception& err) {
    throw std::runtime_error(fmt::format("{}: image {} of {} (t = {}) no longer reads: {}", path_.string(), e.number,
                                         rooted_topic(e.stream == LiveStream::kHuman ? topics_.human : topics_.robot), e.t,
                                         escape_control(err.what())));
  }
}

BagReport for_each_bag_frame(const std::filesystem::path& bag, const BagTopics& topics, const MapConfig& sensors,
                             const std::function<void(LiveStream, const DepthFrame&)>& visit) {
  const BagFrames frames(bag, topics, sensors);
  for (size_t i = 0; i < frames.frames().size(); ++i) visit(frames.frames()[i].stream, frames.load(i));
  return frames.report();
}

std::string rooted_topic(const std::string& topic) { return topic.empty() || topic[0] == '/' ? topic : "/" + topic; }

}  // namespace coexplore::ros1
