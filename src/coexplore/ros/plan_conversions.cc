// Plans, candidate markers and point clouds (conversions.h).
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "coexplore/ros/conversions.h"

namespace coexplore::ros1 {
namespace {

// A geometry_msgs Point or Vector3 of v.
template <typename Msg>
Msg xyz(const Eigen::Vector3d& v) {
  Msg m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

std_msgs::ColorRGBA colour(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

// Marker line spacing (m): fine enough for a 2 m primitive to look smooth.
constexpr double kMarkerSpacing = 0.1;

}  // namespace

nav_msgs::Path path_from_plan(const Plan& plan, const std::string& frame) {
  nav_msgs::Path path;
  path.header.stamp = stamp(plan.t);
  path.header.frame_id = frame;
  path.poses.reserve(plan.trajectory.size());
  for (const TrajectorySample& s : plan.trajectory) {
    geometry_msgs::PoseStamped pose;
    pose.header.stamp = stamp(s.t);
    pose.header.frame_id = frame;
    pose.pose.position = xyz<geometry_msgs::Point>(s.position);
    pose.pose.orientation = quaternion_of_yaw(s.yaw);
    path.poses.push_back(pose);
  }
  return path;
}

trajectory_msgs::MultiDOFJointTrajectory trajectory_from_plan(const Plan& plan, const std::string& frame,
                                                              const std::string& joint) {
  trajectory_msgs::MultiDOFJointTrajectory traj;
  traj.header.stamp = stamp(plan.t);
  traj.header.frame_id = frame;
  traj.joint_names = {joint};
  traj.points.reserve(plan.trajectory.size());
  for (const TrajectorySample& s : plan.trajectory) {
    // Yaw rate and the accelerations come from the primitive at the sample's offset.
    const RobotState full = plan.chosen().state_at(s.t - plan.t);
    trajectory_msgs::MultiDOFJointTrajectoryPoint pt;
    geometry_msgs::Transform tf;
    tf.translation = xyz<geometry_msgs::Vector3>(s.position);
    tf.rotation = quaternion_of_yaw(s.yaw);
    pt.transforms = {tf};
    geometry_msgs::Twist v, a;
    v.linear = xyz<geometry_msgs::Vector3>(s.velocity);
    v.angular.z = full.yaw_rate;
    a.linear = xyz<geometry_msgs::Vector3>(full.world_acceleration());
    a.angular.z = full.yaw_accel;
    pt.velocities = {v};
    pt.accelerations = {a};
    pt.time_from_start = ros::Duration(s.t - plan.t);
    traj.points.push_back(pt);
  }
  return traj;
}

std::vector<TimedState> states_from_trajectory(const trajectory_msgs::MultiDOFJointTrajectory& traj) {
  std::vector<TimedState> out;
  out.reserve(traj.points.size());
  const double t0 = seconds(traj.header.stamp);
  for (size_t i = 0; i < traj.points.size(); ++i) {
    const auto& pt = traj.points[i];
    if (pt.transforms.size() != 1 || pt.velocities.size() != 1 || pt.accelerations.size() > 1) {
      throw std::invalid_argument(fmt::format("trajectory point {} has {} transforms, {} velocities and {} accelerations, expected one "
                       "each (accelerations optional)",
                       i, pt.transforms.size(), pt.velocities.size(), pt.accelerations.size()));
    }
    const auto& p = pt.transforms[0].translation;
    const auto& v = pt.velocities[0];
    TimedState ts;
    ts.t = t0 + pt.time_from_start.toSec();
    RobotState& s = ts.state;
    s.position = {p.x, p.y, p.z};
    s.yaw = yaw_of(pt.transforms[0].rotation);
    const Eigen::Vector3d heading(std::cos(s.yaw), std::sin(s.yaw), 0.0);
    s.v_x = Eigen::Vector3d(v.linear.x, v.linear.y, v.linear.z).dot(heading);
    s.v_z = v.linear.z;
    s.yaw_rate = v.angular.z;
    if (!pt.accelerations.empty()) {
      const auto& a = pt.accelerations[0];
      s.a_x = Eigen::Vector3d(a.linear.x, a.linear.y, a.linear.z).dot(heading);
      s.a_z = a.linear.z;
      s.yaw_accel = a.angular.z;
    }
    if (!s.finite() || !std::isfinite(ts.t)) throw std::invalid_argument(fmt::format("trajectory point {} is not finite", i));
    if (!out.empty() && ts.t < out.back().t) throw std::invalid_argument(fmt::format("trajectory point {} goes back in time", i));
    out.push_back(ts);
  }
  return out;
}

visualization_msgs::MarkerArray candidate_markers(const PlanResult& result, const std::string& frame,
                                                  const ros::Time& t) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame;
  clear.header.stamp = t;
  clear.ns = "candidates";
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const CandidateEvaluation& c : result.candidates) {
    if (c.feasible() && c.scored() && std::isfinite(c.score)) {
      lo = std::min(lo, c.score);
      hi = std::max(hi, c.score);
    }
  }
  for (size_t i = 0; i < result.candidates.size(); ++i) {
    const CandidateEvaluation& c = result.candidates[i];
    visualization_msgs::Marker m;
    m.header = clear.header;
    m.ns = "candidates";
    m.id = static_cast<int>(i);
    m.type = visualization_msgs::Marker::LINE_STRIP;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    const bool chosen = static_cast<int>(i) == result.chosen;
    m.scale.x = chosen ? 0.08 : 0.03;
    if (!c.feasible()) {
      m.color = colour(0.5f, 0.5f, 0.5f, 0.6f);
    } else if (c.scored() && std::isfinite(c.score)) {
      const float s = hi > lo ? static_cast<float>((c.score - lo) / (hi - lo)) : 1.0f;
      m.color = colour(s, 0.2f, 1.0f - s, 1.0f);
    } else {
      m.color = colour(1.0f, 1.0f, 1.0f, 0.8f);  // feasible, not scored (a fallback that was not needed)
    }
    for (const Eigen::Vector3d& p : c.primitive.sample_positions(kMarkerSpacing)) m.points.push_back(xyz<geometry_msgs::Point>(p));
    array.markers.push_back(std::move(m));
  }
  return array;
}

sensor_msgs::PointCloud2 cloud_from_points(std::span<const Eigen::Vector3f> points, const std::string& frame,
                                           const ros::Time& t) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.stamp = t;
  cloud.header.frame_id = frame;
  cloud.height = 1;
  cloud.width = static_cast<uint32_t>(points.size());
  const char* names[3] = {"x", "y", "z"};
  for (uint32_t i = 0; i < 3; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    cloud.fields.push_back(f);
  }
  cloud.is_bigendian = std::endian::native == std::endian::big;
  cloud.point_step = 12;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.is_dense = true;
  cloud.data.resize(static_cast<size_t>(cloud.row_step));
  for (size_t i = 0; i < points.size(); ++i) std::memcpy(cloud.data.data() + 12 * i, points[i].data(), 12);
  return cloud;
}

std::vector<Eigen::Vector3f> points_from_cloud(const sensor_msgs::PointCloud2& cloud) {
  int offset[3] = {-1, -1, -1};
  const char* names[3] = {"x", "y", "z"};
  for (const auto& f : cloud.fields) {
    for (int a = 0; a < 3; ++a) {
      if (f.name != names[a]) continue;
      if (f.datatype != sensor_msgs::PointField::FLOAT32 || f.count != 1) {
        throw std::invalid_argument(fmt::format("point cloud field {} is not one float32", f.name));
      }
      if (f.offset + 4 > cloud.point_step) throw std::invalid_argument(fmt::format("point cloud field {} lies outside the point", f.name));
      offset[a] = static_cast<int>(f.offset);
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (offset[a] < 0) throw std::invalid_argument(fmt::format("point cloud has no {} field", names[a]));
  }
  if (cloud.is_bigendian != (std::endian::native == std::endian::big)) throw std::invalid_argument("point cloud byte order is not the host's");
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  if (cloud.row_step < static_cast<uint64_t>(cloud.point_step) * cloud.width ||
      cloud.data.size() < static_cast<size_t>(cloud.row_step) * cloud.height) {
    throw std::invalid_argument(fmt::format("point cloud holds {} bytes, too few for {} x {} points of {} bytes", cloud.data.size(),
                     cloud.width, cloud.height, cloud.point_step));
  }
  std::vector<Eigen::Vector3f> out(n);
  for (uint32_t r = 0; r < cloud.height; ++r) {
    for (uint32_t c = 0; c < cloud.width; ++c) {
      const uint8_t* p = cloud.data.data() + static_cast<size_t>(r) * cloud.row_step +
                         static_cast<size_t>(c) * cloud.point_step;
      Eigen::Vector3f& q = out[static_cast<size_t>(r) * cloud.width + c];
      for (int a = 0; a < 3; ++a) std::memcpy(&q[a], p + offset[a], 4);
    }
  }
  return out;
}

}  // namespace coexplore::ros1
