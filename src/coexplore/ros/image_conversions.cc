// Depth images, camera models, poses and odometry (conversions.h).
#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "coexplore/ros/conversions.h"

namespace coexplore::ros1 {
namespace {

void check_finite(double v, const char* field) {
  if (!std::isfinite(v)) throw std::invalid_argument(fmt::format("{} is not finite ({})", field, v));
}

// Reads one `T` stored in the image's byte order at p.
template <typename T>
T read_value(const uint8_t* p, bool big_endian) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) {
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

}  // namespace

double seconds(const ros::Time& t) { return static_cast<double>(t.sec) + 1e-9 * static_cast<double>(t.nsec); }

ros::Time stamp(double t) {
  if (!(t >= 0 && t < 4.0e9)) throw std::invalid_argument(fmt::format("time {} s is not a ROS 1 stamp (0 <= t < 4e9)", t));
  return ros::Time().fromSec(t);
}

DepthImage depth_from_image(const sensor_msgs::Image& image, double depth_scale) {
  const bool u16 = image.encoding == "16UC1" || image.encoding == "mono16";
  if (!u16 && image.encoding != "32FC1") {
    throw std::invalid_argument(fmt::format("depth image encoding '{}' is not 16UC1 or 32FC1", image.encoding));
  }
  if (u16) {
    try {
      check_depth_scale(depth_scale);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("{} (a 16UC1 image)", e.what()));
    }
  }
  const size_t bytes = u16 ? 2 : 4;
  if (image.width == 0 || image.height == 0) throw std::invalid_argument(fmt::format("depth image is {}x{}", image.width, image.height));
  if (image.step < image.width * bytes) {
    throw std::invalid_argument(fmt::format("depth image step {} is shorter than a row ({} x {} bytes)", image.step, image.width, bytes));
  }
  if (image.data.size() < static_cast<size_t>(image.step) * image.height) {
    throw std::invalid_argument(fmt::format("depth image holds {} bytes, {} rows of {} need {}", image.data.size(), image.height,
                     image.step, static_cast<size_t>(image.step) * image.height));
  }
  DepthImage d{static_cast<int>(image.width), static_cast<int>(image.height), {}};
  d.depth.resize(static_cast<size_t>(image.width) * image.height);
  const bool big = image.is_bigendian != 0;
  for (uint32_t v = 0; v < image.height; ++v) {
    const uint8_t* row = image.data.data() + static_cast<size_t>(v) * image.step;
    float* out = d.depth.data() + static_cast<size_t>(v) * image.width;
    for (uint32_t u = 0; u < image.width; ++u) {
      if (u16) {
        out[u] = static_cast<float>(read_value<uint16_t>(row + 2 * u, big) * depth_scale);
      } else {
        const float z = read_value<float>(row + 4 * u, big);
        out[u] = std::isfinite(z) && z > 0.0f ? z : 0.0f;
      }
    }
  }
  return d;
}

sensor_msgs::Image image_from_depth(const DepthImage& depth, const std::string& encoding, double depth_scale) {
  if (depth.width <= 0 || depth.height <= 0 || depth.depth.size() != static_cast<size_t>(depth.width) * depth.height) {
    throw std::invalid_argument(fmt::format("depth image {}x{} holds {} values", depth.width, depth.height, depth.depth.size()));
  }
  const bool u16 = encoding == "16UC1";
  if (!u16 && encoding != "32FC1") throw std::invalid_argument(fmt::format("encoding '{}' is not 16UC1 or 32FC1", encoding));
  if (u16) {
    try {
      check_depth_scale(depth_scale);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("{} (a 16UC1 image)", e.what()));
    }
  }
  sensor_msgs::Image img;
  img.width = static_cast<uint32_t>(depth.width);
  img.height = static_cast<uint32_t>(depth.height);
  img.encoding = encoding;
  img.is_bigendian = std::endian::native == std::endian::big;
  img.step = img.width * (u16 ? 2 : 4);
  img.data.resize(static_cast<size_t>(img.step) * img.height);
  for (size_t i = 0; i < depth.depth.size(); ++i) {
    const float z = depth.depth[i];
    const bool hit = std::isfinite(z) && z > 0.0f;
    if (u16) {
      const double units = hit ? std::round(z / depth_scale) : 0.0;
      const uint16_t value = units <= std::numeric_limits<uint16_t>::max() ? static_cast<uint16_t>(units) : 0;
      std::memcpy(img.data.data() + 2 * i, &value, 2);
    } else {
      const float value = hit ? z : 0.0f;
      std::memcpy(img.data.data() + 4 * i, &value, 4);
    }
  }
  return img;
}

DepthCamera camera_from_info(const sensor_msgs::CameraInfo& info, const DepthCamera& configured) {
  for (size_t i = 0; i < info.D.size(); ++i) {
    if (info.D[i] != 0.0) throw std::invalid_argument(fmt::format("camera_info D[{}] = {}: depth images must be rectified", i, info.D[i]));
  }
  if (info.K[1] != 0.0) throw std::invalid_argument(fmt::format("camera_info K has skew {}", info.K[1]));
  if (info.binning_x > 1 || info.binning_y > 1) {
    throw std::invalid_argument(fmt::format("camera_info binning {}x{} is not supported", info.binning_x, info.binning_y));
  }
  if (info.roi.width != 0 && (info.roi.width != info.width || info.roi.height != info.height)) {
    throw std::invalid_argument(fmt::format("camera_info roi {}x{} is not the whole image", info.roi.width, info.roi.height));
  }
  if (info.width == 0 || info.height == 0 || info.width > 1u << 16 || info.height > 1u << 16) {
    throw std::invalid_argument(fmt::format("camera_info size {}x{}", info.width, info.height));
  }
  Intrinsics k;
  k.width = static_cast<int>(info.width);
  k.height = static_cast<int>(info.height);
  k.fx = info.K[0];
  k.cx = info.K[2];
  k.fy = info.K[4];
  k.cy = info.K[5];
  return DepthCamera(k, configured.min_range(), configured.max_range(), configured.downsample());
}

sensor_msgs::CameraInfo info_from_camera(const DepthCamera& camera) {
  const Intrinsics& k = camera.intrinsics();
  sensor_msgs::CameraInfo info;
  info.width = static_cast<uint32_t>(k.width);
  info.height = static_cast<uint32_t>(k.height);
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  return info;
}

DepthFrame frame_from_image(const sensor_msgs::Image& image, const DepthCamera& camera,
                            const Eigen::Isometry3d& world_from_camera, double depth_scale) {
  const Intrinsics& k = camera.intrinsics();
  if (image.width != static_cast<uint32_t>(k.width) || image.height != static_cast<uint32_t>(k.height)) {
    throw std::invalid_argument(fmt::format("image is {}x{}, the camera {}x{}", image.width, image.height, k.width, k.height));
  }
  return DepthFrame{seconds(image.header.stamp), world_from_camera, depth_from_image(image, depth_scale), camera};
}

DepthFrame frame_from_messages(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                               const Eigen::Isometry3d& world_from_camera, const DepthCamera& configured,
                               double depth_scale) {
  if (image.header.stamp != info.header.stamp) {
    throw std::invalid_argument(fmt::format("image stamp {} s and camera_info stamp {} s differ", seconds(image.header.stamp),
                     seconds(info.header.stamp)));
  }
  if (image.width != info.width || image.height != info.height) {
    throw std::invalid_argument(fmt::format("image is {}x{}, camera_info says {}x{}", image.width, image.height, info.width, info.height));
  }
  return frame_from_image(image, camera_from_info(info, configured), world_from_camera, depth_scale);
}

Eigen::Isometry3d isometry(const geometry_msgs::Transform& tf) {
  const Eigen::Vector3d p(tf.translation.x, tf.translation.y, tf.translation.z);
  Eigen::Quaterniond q(tf.rotation.w, tf.rotation.x, tf.rotation.y, tf.rotation.z);
  if (!p.allFinite()) throw std::invalid_argument("transform translation is not finite");
  if (!q.coeffs().allFinite() || q.norm() < 1e-6) throw std::invalid_argument("transform rotation is not a quaternion (zero or not finite)");
  q.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = p;
  return pose;
}

geometry_msgs::Transform transform(const Eigen::Isometry3d& pose) {
  if (!pose.matrix().allFinite()) throw std::invalid_argument("pose is not finite");
  const Eigen::Quaterniond q(pose.linear());
  geometry_msgs::Transform tf;
  tf.translation.x = pose.translation().x();
  tf.translation.y = pose.translation().y();
  tf.translation.z = pose.translation().z();
  tf.rotation.x = q.x();
  tf.rotation.y = q.y();
  tf.rotation.z = q.z();
  tf.rotation.w = q.w();
  return tf;
}

std::string tf2_frame_id(const std::string& frame_id) {
  return frame_id.starts_with('/') ? frame_id.substr(1) : frame_id;
}

std::optional<geometry_msgs::TransformStamped> transform_at(const tf2::BufferCore& tf, const std::string& target,
                                                            const std::string& source, const ros::Time& t) {
  try {
    if (!t.isZero()) {
      if (tf.canTransform(target, source, t)) return tf.lookupTransform(target, source, t);
      return std::nullopt;
    }
    const ros::Time just_after(0, 1);
    if (tf.canTransform(target, source, just_after)) return tf.lookupTransform(target, source, just_after);
    if (tf.canTransform(target, source, t)) {
      geometry_msgs::TransformStamped latest = tf.lookupTransform(target, source, t);
      if (latest.header.stamp.isZero()) return latest;
    }
  } catch (const std::runtime_error&) {  // tf2's exceptions: not available after all
  }
  return std::nullopt;
}

double yaw_of(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::Quaternion quaternion_of_yaw(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

RobotState state_from_odometry(const nav_msgs::Odometry& odom) {
  const auto& p = odom.pose.pose.position;
  const auto& q = odom.pose.pose.orientation;
  const auto& v = odom.twist.twist;
  check_finite(p.x + p.y + p.z, "odometry position");
  check_finite(q.x + q.y + q.z + q.w, "odometry orientation");
  check_finite(v.linear.x + v.linear.z + v.angular.z, "odometry twist");
  RobotState s = RobotState::At({p.x, p.y, p.z}, yaw_of(q));
  s.v_x = v.linear.x;
  s.v_z = v.linear.z;
  s.yaw_rate = v.angular.z;
  return s;
}

nav_msgs::Odometry odometry_from_state(const RobotState& s, const ros::Time& t, const std::string& world_frame,
                                       const std::string& body_frame) {
  nav_msgs::Odometry o;
  o.header.stamp = t;
  o.header.frame_id = world_frame;
  o.child_frame_id = body_frame;
  o.pose.pose.position.x = s.position.x();
  o.pose.pose.position.y = s.position.y();
  o.pose.pose.position.z = s.position.z();
  o.pose.pose.orientation = quaternion_of_yaw(s.yaw);
  o.twist.twist.linear.x = s.v_x;
  o.twist.twist.linear.z = s.v_z;
  o.twist.twist.angular.z = s.yaw_rate;
  return o;
}

}  // namespace coexplore::ros1
