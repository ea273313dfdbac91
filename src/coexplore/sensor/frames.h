#pragma once
// Frame conventions. Camera: z forward, x right, y down. Body: x forward,
// y left, z up. Poses are world-from-frame isometries.

#include <Eigen/Geometry>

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

}  // namespace coexplore
