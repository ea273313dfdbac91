#pragma once
// Frame conventions. Camera: z forward, x right, y down. Body: x forward,
// y left, z up. Poses are world-from-frame isometries.

#include <Eigen/Geometry>
#include <cmath>

namespace coexplore {

/// Rotation taking camera-frame vectors to body-frame vectors for a camera
/// looking along the body's x axis.
inline Eigen::Matrix3d body_R_camera() {
  Eigen::Matrix3d r;
  r << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return r;
}

/// World-from-camera pose of a forward camera on a body at `position` with
/// heading `yaw` (rad about world z) and level attitude.
inline Eigen::Isometry3d camera_pose_from_yaw(const Eigen::Vector3d& position, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * body_R_camera();
  t.translation() = position;
  return t;
}

/// Heading (rad about world z) of a camera's optical axis; for an axis
/// pointing straight up or down, the heading its image's up direction
/// (-y) points along. The inverse of camera_pose_from_yaw's yaw.
inline double camera_yaw(const Eigen::Isometry3d& world_from_camera) {
  const Eigen::Vector3d axis = world_from_camera.linear().col(2);
  if (axis.head<2>().norm() > 1e-9) return std::atan2(axis.y(), axis.x());
  const Eigen::Vector3d up = -world_from_camera.linear().col(1);
  return std::atan2(up.y(), up.x());
}

}  // namespace coexplore
