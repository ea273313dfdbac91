#include "coexplore/planning/primitive_library.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coexplore {

namespace {
std::vector<double> linspace(double lo, double hi, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = n == 1 ? lo : lo + (hi - lo) * i / (n - 1);
  if (n % 2 == 1 && lo == -hi) v[n / 2] = 0.0;  // exact zero in the middle of a symmetric grid
  return v;
}

void check_grid(const std::vector<double>& g, const char* name) {
  for (size_t i = 0; i < g.size(); ++i) {
    if (!std::isfinite(g[i]))
      throw std::invalid_argument(fmt::format("primitives.{}[{}] must be finite, got {}", name, i, g[i]));
    for (size_t j = 0; j < i; ++j)
      if (g[j] == g[i])
        throw std::invalid_argument(fmt::format("primitives.{} has duplicate value {}", name, g[i]));
  }
}

void check_positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(fmt::format("primitives.{} must be positive, got {}", name, v));
}
}  // namespace

PrimitiveLibraryConfig PrimitiveLibraryConfig::PaperSim() {
  PrimitiveLibraryConfig c;
  c.v_max = 0.75;
  c.yaw_rates = linspace(-0.25, 0.25, 7);
  c.vertical_speeds = {-0.25, 0.0, 0.25};
  c.turn_yaw_rate = 0.25;
  return c;
}

PrimitiveLibraryConfig PrimitiveLibraryConfig::PaperHw() {
  PrimitiveLibraryConfig c;
  c.v_max = 0.40;
  c.yaw_rates = linspace(-0.25, 0.25, 5);
  c.vertical_speeds = {-0.15, 0.0, 0.15};
  c.sample_step = 0.1;
  c.turn_yaw_rate = 0.25;
  return c;
}

PrimitiveLibraryConfig PrimitiveLibraryConfig::Preset(const std::string& name) {
  if (name == "paper_sim") return PaperSim();
  if (name == "paper_hw") return PaperHw();
  throw std::invalid_argument(
      fmt::format("unknown primitive preset '{}' (expected paper_sim or paper_hw)", name));
}

void PrimitiveLibraryConfig::validate() const {
  if (yaw_rates.empty())
    throw std::invalid_argument("primitives.yaw_rates is empty: the library has no forward primitive");
  if (vertical_speeds.empty())
    throw std::invalid_argument(
        "primitives.vertical_speeds is empty: the library has no forward primitive");
  if (!(v_max > 0.0) || !std::isfinite(v_max))
    throw std::invalid_argument(fmt::format(
        "primitives.v_max must be positive (no forward primitive otherwise), got {}", v_max));
  check_grid(yaw_rates, "yaw_rates");
  check_grid(vertical_speeds, "vertical_speeds");
  check_positive(duration, "duration");
  check_positive(sample_step, "sample_step");
  check_positive(turn_yaw_rate, "turn_yaw_rate");
  if (!(blend_time >= 0.0) || !(blend_time <= duration))
    throw std::invalid_argument(fmt::format(
        "primitives.blend_time must be in [0, duration={}], got {}", duration, blend_time));
}

double PrimitiveLibraryConfig::max_speed() const {
  double v = v_max;
  for (double vz : vertical_speeds) v = std::max(v, std::fabs(vz));
  return v;
}

double PrimitiveLibraryConfig::max_yaw_rate() const {
  double w = turn_yaw_rate;
  for (double r : yaw_rates) w = std::max(w, std::fabs(r));
  return w;
}

void PrimitiveLibrary::check_start(const RobotState& s) const {
  const double tau = config_.blend_time, v = config_.max_speed(), w = config_.max_yaw_rate();
  const std::string speed = fmt::format("speed {:g} m/s", v), turn = fmt::format("yaw rate {:g} rad/s", w);
  auto check = [&](double value, double bound, const char* name, const char* unit, const std::string& of) {
    if (!(std::fabs(value) <= bound)) {
      throw std::invalid_argument(fmt::format("planner: start state {} = {:g} {} exceeds the bound {:g} {} ({:g} x "
                                              "the primitive library's fastest {}; DECISIONS.md, Start-state bound)",
                                              name, value, unit, bound, unit, kStartStateFactor, of));
    }
  };
  check(s.v_x, kStartStateFactor * v, "v_x", "m/s", speed);
  check(s.v_z, kStartStateFactor * v, "v_z", "m/s", speed);
  check(s.yaw_rate, kStartStateFactor * w, "yaw_rate", "rad/s", turn);
  // An acceleration acts only within a blend: bounded by the speed it adds there.
  if (tau > 0.0) {
    const std::string per = fmt::format(" per blend_time {:g} s", tau);
    check(s.a_x, kStartStateFactor * v / tau, "a_x", "m/s^2", speed + per);
    check(s.a_z, kStartStateFactor * v / tau, "a_z", "m/s^2", speed + per);
    check(s.yaw_accel, kStartStateFactor * w / tau, "yaw_accel", "rad/s^2", turn + per);
  }
}

PrimitiveLibrary::PrimitiveLibrary(PrimitiveLibraryConfig config) : config_(std::move(config)) {
  config_.validate();
}

std::vector<MotionPrimitive> PrimitiveLibrary::forward(const RobotState& start) const {
  std::vector<MotionPrimitive> out;
  out.reserve(config_.num_forward());
  for (double vz : config_.vertical_speeds)
    for (double w : config_.yaw_rates)
      out.emplace_back(start, PrimitiveCommand{config_.v_max, vz, w}, config_.duration,
                       config_.blend_time, PrimitiveKind::kForward);
  return out;
}

std::vector<MotionPrimitive> PrimitiveLibrary::turn_in_place(const RobotState& start) const {
  const double first = start.yaw_rate >= 0.0 ? config_.turn_yaw_rate : -config_.turn_yaw_rate;
  std::vector<MotionPrimitive> out;
  for (double w : {first, -first})
    out.emplace_back(start, PrimitiveCommand{0.0, 0.0, w}, config_.duration, config_.blend_time,
                     PrimitiveKind::kTurnInPlace);
  return out;
}

MotionPrimitive PrimitiveLibrary::hover(const RobotState& start) const {
  return MotionPrimitive(start, PrimitiveCommand{}, config_.duration, config_.blend_time,
                         PrimitiveKind::kHover);
}

}  // namespace coexplore
