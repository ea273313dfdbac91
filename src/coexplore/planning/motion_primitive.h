#pragma once
// A forward-arc motion primitive (Tabib et al. 2021, after Yang et al.): a
// commanded body forward speed v_x, vertical speed v_z and yaw rate held for a
// duration T, the heading following the yaw, entered from the current state by
// a short C1 blend so that velocity and acceleration stay continuous.

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

#include "coexplore/planning/robot_state.h"

namespace coexplore {

/// The most collision samples one primitive is sampled at (sample_times):
/// far above what the start-state bound allows (kStartStateFactor).
inline constexpr size_t kMaxPrimitiveSamples = 1'000'000;

/// What a primitive is for: the forward library, or one of the fallbacks.
enum class PrimitiveKind { kForward, kTurnInPlace, kHover };

/// "forward", "turn_in_place" or "hover".
const char* to_string(PrimitiveKind kind);

/// The commanded velocities of a primitive: the values held after the blend.
struct PrimitiveCommand {
  double v_x = 0.0;       ///< m/s, body forward speed
  double v_z = 0.0;       ///< m/s, vertical speed
  double yaw_rate = 0.0;  ///< rad/s
};

/// One primitive from a given start state.
///
/// Each command channel u in {v_x, v_z, yaw_rate} follows, for t in [0, tau]
/// (tau = blend time), the cubic Hermite curve from (u0, du0) = the start
/// state's value and derivative to (u1, 0) = the command at rest, and is held
/// at u1 for t in [tau, T]. The commands are therefore C1 in time: velocities
/// and accelerations are continuous at t = 0 (with the previous state) and at
/// t = tau; jerk jumps. With tau = 0 the velocity jumps to the command.
///
/// Pose at t: yaw and z are closed form (integrals of the Hermite curve). The
/// horizontal position during the blend is the integral of v_x(s) [cos, sin](yaw(s)),
/// computed by composite 4-point Gauss-Legendre on sub-intervals of at most
/// 0.05 s (exact for degree-7 polynomials; error far below 1e-9 m for these
/// speeds). After the blend the path is the closed-form circular arc (or line)
/// of constant v_x and yaw rate, joined with the constant climb v_z.
class MotionPrimitive {
 public:
  /// Throws std::invalid_argument for a non-finite start or command, a
  /// non-positive duration, or a blend time outside [0, duration].
  MotionPrimitive(const RobotState& start, const PrimitiveCommand& command, double duration,
                  double blend_time, PrimitiveKind kind = PrimitiveKind::kForward);

  const RobotState& start() const { return start_; }
  const PrimitiveCommand& command() const { return cmd_; }
  double duration() const { return duration_; }
  double blend_time() const { return tau_; }
  PrimitiveKind kind() const { return kind_; }

  /// Full state (pose, velocities, their derivatives) at time t, clamped to [0, T].
  RobotState state_at(double t) const;
  /// state_at(duration()).
  const RobotState& end_state() const { return end_; }
  /// World-from-camera pose of the forward camera at the end of the primitive.
  Eigen::Isometry3d end_viewpoint() const;

  /// An upper bound on the speed |world velocity| over [0, T]: the Hermite
  /// curve stays within max(|u0|, |u1|) + tau |du0| * 4/27 of zero.
  double speed_bound() const;
  /// Positions at uniform times 0 = t_0 < ... < t_n = T with consecutive
  /// samples at most `max_spacing` apart (using speed_bound()); at least two.
  /// Throws std::invalid_argument for a non-positive spacing, or when that
  /// needs more than kMaxPrimitiveSamples samples.
  std::vector<Eigen::Vector3d> sample_positions(double max_spacing) const;
  /// The sample times sample_positions(max_spacing) uses.
  std::vector<double> sample_times(double max_spacing) const;

  /// Short human-readable description, e.g. "forward v_x=0.75 v_z=0 w=-0.25".
  std::string describe() const;

 private:
  struct Channel {
    double u0, du0, u1;
  };
  static double value(const Channel& c, double tau, double t);
  static double deriv(const Channel& c, double tau, double t);
  static double integral(const Channel& c, double tau, double t);
  double yaw_at(double t) const;
  // Horizontal displacement over [ta, tb] within the blend, by quadrature.
  Eigen::Vector2d blend_xy(double ta, double tb) const;
  // Horizontal position at t, integrating from (t_from, xy_from).
  Eigen::Vector2d xy_at(double t, double t_from, const Eigen::Vector2d& xy_from) const;

  RobotState start_;
  PrimitiveCommand cmd_;
  double duration_, tau_;
  PrimitiveKind kind_;
  Channel vx_, vz_, w_;
  Eigen::Vector2d xy_tau_;  // horizontal position at the end of the blend
  RobotState end_;
};

}  // namespace coexplore
