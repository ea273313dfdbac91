#include "coexplore/planning/primitive_library.h"

#include <fmt/format.h>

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
