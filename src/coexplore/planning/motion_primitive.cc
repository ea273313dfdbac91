#include "coexplore/planning/motion_primitive.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "coexplore/sensor/frames.h"

namespace coexplore {

Eigen::Vector3d RobotState::world_velocity() const {
  return {v_x * std::cos(yaw), v_x * std::sin(yaw), v_z};
}

Eigen::Vector3d RobotState::world_acceleration() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {a_x * c - v_x * yaw_rate * s, a_x * s + v_x * yaw_rate * c, a_z};
}

bool RobotState::finite() const {
  return position.allFinite() && std::isfinite(yaw) && std::isfinite(v_x) && std::isfinite(v_z) &&
         std::isfinite(yaw_rate) && std::isfinite(a_x) && std::isfinite(a_z) &&
         std::isfinite(yaw_accel);
}

const char* to_string(PrimitiveKind kind) {
  switch (kind) {
    case PrimitiveKind::kForward: return "forward";
    case PrimitiveKind::kTurnInPlace: return "turn_in_place";
    case PrimitiveKind::kHover: return "hover";
  }
  return "?";
}

namespace {
// Longest quadrature sub-interval within the blend (s).
constexpr double kMaxQuadStep = 0.05;
constexpr double kGlNode[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                               0.8611363115940526};
constexpr double kGlWeight[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                 0.3478548451374538};
}  // namespace

MotionPrimitive::MotionPrimitive(const RobotState& start, const PrimitiveCommand& command,
                                 double duration, double blend_time, PrimitiveKind kind)
    : start_(start), cmd_(command), duration_(duration), tau_(blend_time), kind_(kind) {
  if (!start.finite()) throw std::invalid_argument("primitive start state must be finite");
  if (!std::isfinite(command.v_x) || !std::isfinite(command.v_z) ||
      !std::isfinite(command.yaw_rate))
    throw std::invalid_argument(fmt::format("primitive command must be finite, got v_x={} v_z={} yaw_rate={}",
                                            command.v_x, command.v_z, command.yaw_rate));
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw std::invalid_argument(fmt::format("primitive duration must be positive, got {}", duration));
  if (!(blend_time >= 0.0) || !(blend_time <= duration))
    throw std::invalid_argument(
        fmt::format("primitive blend_time must be in [0, duration={}], got {}", duration, blend_time));
  vx_ = {start.v_x, start.a_x, command.v_x};
  vz_ = {start.v_z, start.a_z, command.v_z};
  w_ = {start.yaw_rate, start.yaw_accel, command.yaw_rate};
  xy_tau_ = start.position.head<2>() + blend_xy(0.0, tau_);
  end_ = state_at(duration_);
}

double MotionPrimitive::value(const Channel& c, double tau, double t) {
  if (tau <= 0.0 || t >= tau) return c.u1;
  const double s = t / tau, s2 = s * s, s3 = s2 * s;
  return c.u0 * (2 * s3 - 3 * s2 + 1) + tau * c.du0 * (s3 - 2 * s2 + s) + c.u1 * (-2 * s3 + 3 * s2);
}

double MotionPrimitive::deriv(const Channel& c, double tau, double t) {
  if (tau <= 0.0 || t >= tau) return 0.0;
  const double s = t / tau, s2 = s * s;
  return (c.u0 * (6 * s2 - 6 * s) + tau * c.du0 * (3 * s2 - 4 * s + 1) + c.u1 * (-6 * s2 + 6 * s)) /
         tau;
}

double MotionPrimitive::integral(const Channel& c, double tau, double t) {
  if (tau <= 0.0) return c.u1 * t;
  if (t <= tau) {
    const double s = t / tau, s2 = s * s, s3 = s2 * s, s4 = s3 * s;
    return tau * (c.u0 * (s4 / 2 - s3 + s) + tau * c.du0 * (s4 / 4 - 2 * s3 / 3 + s2 / 2) +
                  c.u1 * (-s4 / 2 + s3));
  }
  return tau * (c.u0 / 2 + tau * c.du0 / 12 + c.u1 / 2) + c.u1 * (t - tau);
}

double MotionPrimitive::yaw_at(double t) const { return start_.yaw + integral(w_, tau_, t); }

Eigen::Vector2d MotionPrimitive::blend_xy(double ta, double tb) const {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  if (!(tb > ta)) return sum;
  const int n = std::max(1, static_cast<int>(std::ceil((tb - ta) / kMaxQuadStep)));
  const double h = (tb - ta) / n;
  for (int k = 0; k < n; ++k) {
    const double mid = ta + (k + 0.5) * h;
    for (int q = 0; q < 4; ++q) {
      const double t = mid + 0.5 * h * kGlNode[q];
      const double v = value(vx_, tau_, t), yaw = yaw_at(t);
      sum += (0.5 * h * kGlWeight[q] * v) * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    }
  }
  return sum;
}

Eigen::Vector2d MotionPrimitive::xy_at(double t, double t_from, const Eigen::Vector2d& xy_from) const {
  if (t <= tau_) return xy_from + blend_xy(t_from, t);
  // Closed-form arc of constant speed and yaw rate from the end of the blend.
  const double dt = t - tau_;
  const double yaw_a = yaw_at(tau_);
  const double v = cmd_.v_x, w = cmd_.yaw_rate;
  if (std::fabs(w * dt) < 1e-9) {
    const double ym = yaw_a + 0.5 * w * dt;
    return xy_tau_ + v * dt * Eigen::Vector2d(std::cos(ym), std::sin(ym));
  }
  const double yaw_b = yaw_a + w * dt;
  return xy_tau_ + (v / w) * Eigen::Vector2d(std::sin(yaw_b) - std::sin(yaw_a),
                                             std::cos(yaw_a) - std::cos(yaw_b));
}

RobotState MotionPrimitive::state_at(double t) const {
  t = std::clamp(t, 0.0, duration_);
  RobotState s;
  const Eigen::Vector2d xy = xy_at(t, 0.0, start_.position.head<2>());
  s.position = {xy.x(), xy.y(), start_.position.z() + integral(vz_, tau_, t)};
  s.yaw = yaw_at(t);
  s.v_x = value(vx_, tau_, t);
  s.v_z = value(vz_, tau_, t);
  s.yaw_rate = value(w_, tau_, t);
  s.a_x = deriv(vx_, tau_, t);
  s.a_z = deriv(vz_, tau_, t);
  s.yaw_accel = deriv(w_, tau_, t);
  return s;
}

Eigen::Isometry3d MotionPrimitive::end_viewpoint() const {
  return camera_pose_from_yaw(end_.position, end_.yaw);
}

double MotionPrimitive::speed_bound() const {
  auto bound = [&](const Channel& c) {
    return std::max(std::fabs(c.u0), std::fabs(c.u1)) + tau_ * std::fabs(c.du0) * (4.0 / 27.0);
  };
  return std::hypot(bound(vx_), bound(vz_));
}

std::vector<double> MotionPrimitive::sample_times(double max_spacing) const {
  if (!(max_spacing > 0.0) || !std::isfinite(max_spacing))
    throw std::invalid_argument(fmt::format("sample spacing must be positive, got {}", max_spacing));
  const double length = speed_bound() * duration_;
  // Counted in double: the int of a huge speed's count would overflow.
  const double count = std::max(1.0, std::ceil(length / max_spacing));
  if (!(count <= static_cast<double>(kMaxPrimitiveSamples)))
    throw std::invalid_argument(fmt::format("{}: a path of {:g} m at most {:g} m apart needs {:g} samples, more "
                                            "than {}",
                                            describe(), length, max_spacing, count, kMaxPrimitiveSamples));
  const size_t n = static_cast<size_t>(count);
  std::vector<double> times(n + 1);
  for (size_t k = 0; k <= n; ++k) times[k] = duration_ * static_cast<double>(k) / static_cast<double>(n);
  times[n] = duration_;
  return times;
}

std::vector<Eigen::Vector3d> MotionPrimitive::sample_positions(double max_spacing) const {
  const std::vector<double> times = sample_times(max_spacing);
  std::vector<Eigen::Vector3d> out;
  out.reserve(times.size());
  Eigen::Vector2d xy = start_.position.head<2>();
  double t_prev = 0.0;
  for (double t : times) {
    // Within the blend, integrate incrementally from the previous sample;
    // after it xy_at is closed form and ignores (t_prev, xy).
    xy = xy_at(t, t_prev, xy);
    t_prev = t;
    out.emplace_back(xy.x(), xy.y(), start_.position.z() + integral(vz_, tau_, t));
  }
  return out;
}

std::string MotionPrimitive::describe() const {
  return fmt::format("{} v_x={:g} v_z={:g} yaw_rate={:g} T={:g}", to_string(kind_), cmd_.v_x, cmd_.v_z,
                     cmd_.yaw_rate, duration_);
}

}  // namespace coexplore
