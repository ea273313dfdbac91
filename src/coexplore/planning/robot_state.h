#pragma once
// The robot's reference state: pose (position and heading, level attitude),
// body-frame velocities and their time derivatives. Carrying the derivatives
// lets each new primitive start with the acceleration the previous one ended
// with, so the flown reference is acceleration-continuous across replans.

#include <Eigen/Core>

namespace coexplore {

/// State of the unicycle-like robot model: world position, yaw about world z,
/// body forward speed v_x (along the heading), world vertical speed v_z, yaw
/// rate, and the time derivatives of those three commands.
struct RobotState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;         ///< rad, about world z; the heading the body x axis points along
  double v_x = 0.0;         ///< m/s, body forward speed
  double v_z = 0.0;         ///< m/s, world vertical speed
  double yaw_rate = 0.0;    ///< rad/s
  double a_x = 0.0;         ///< m/s^2, d(v_x)/dt
  double a_z = 0.0;         ///< m/s^2, d(v_z)/dt
  double yaw_accel = 0.0;   ///< rad/s^2, d(yaw_rate)/dt

  /// A robot at rest at `p` with heading `yaw`.
  static RobotState At(const Eigen::Vector3d& p, double yaw) {
    RobotState s;
    s.position = p;
    s.yaw = yaw;
    return s;
  }
  /// World-frame linear velocity: v_x along the heading plus v_z up.
  Eigen::Vector3d world_velocity() const;
  /// World-frame linear acceleration (tangential a_x, centripetal v_x * yaw_rate, vertical a_z).
  Eigen::Vector3d world_acceleration() const;
  /// True when every member is finite.
  bool finite() const;
};

}  // namespace coexplore
