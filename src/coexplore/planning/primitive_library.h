#pragma once
// The forward-arc primitive library: a grid over (yaw rate, vertical speed) at
// forward speed v_max, plus the turn-in-place and hover fallbacks, with the
// presets of the paper's Table I.

#include <string>
#include <vector>

#include "coexplore/planning/motion_primitive.h"

namespace coexplore {

/// How many times the library's fastest commands a start state may move at
/// (DECISIONS.md, "Start-state bound"): a flown reference stays within about
/// twice them, and the collision samples grow with the start's speed.
inline constexpr double kStartStateFactor = 10.0;

/// Parameters of the primitive library.
struct PrimitiveLibraryConfig {
  double v_max = 0.75;                                   ///< m/s, forward speed of every forward primitive
  std::vector<double> yaw_rates;                         ///< rad/s, grid of commanded yaw rates
  std::vector<double> vertical_speeds;                   ///< m/s, grid of commanded vertical speeds
  double duration = 2.0;                                 ///< s, T of every primitive
  double blend_time = 0.5;                               ///< s, C1 transition from the current state
  double sample_step = 0.15;                             ///< m, max spacing of collision samples (capped at res/2)
  double turn_yaw_rate = 0.25;                           ///< rad/s, |yaw rate| of the turn-in-place fallbacks

  /// Table I simulation: 21 primitives = 7 yaw rates in [-0.25, 0.25] rad/s x
  /// 3 vertical speeds {-0.25, 0, 0.25} m/s at 0.75 m/s.
  static PrimitiveLibraryConfig PaperSim();
  /// Table I hardware: 15 primitives = 5 yaw rates in [-0.25, 0.25] rad/s x
  /// 3 vertical speeds {-0.15, 0, 0.15} m/s at 0.40 m/s.
  static PrimitiveLibraryConfig PaperHw();
  /// A preset by name: "paper_sim" or "paper_hw"; throws std::invalid_argument otherwise.
  static PrimitiveLibraryConfig Preset(const std::string& name);

  /// The fastest linear speed a command reaches: max(v_max, |vertical_speeds|) (m/s).
  double max_speed() const;
  /// The fastest yaw rate a command reaches: max(turn_yaw_rate, |yaw_rates|) (rad/s).
  double max_yaw_rate() const;
  /// Number of forward primitives (yaw rates x vertical speeds).
  size_t num_forward() const { return yaw_rates.size() * vertical_speeds.size(); }
  /// Throws std::invalid_argument naming the bad value: no forward primitive
  /// (an empty grid or v_max <= 0), non-positive durations, steps or turn rate,
  /// a blend longer than T, non-finite or duplicate grid values.
  void validate() const;
};

/// Generates primitives from a start state, in a fixed order.
class PrimitiveLibrary {
 public:
  /// Validates the config.
  explicit PrimitiveLibrary(PrimitiveLibraryConfig config);

  const PrimitiveLibraryConfig& config() const { return config_; }

  /// Throws std::invalid_argument naming the member and its value unless
  /// |v_x| and |v_z| are within kStartStateFactor x max_speed(), |yaw_rate|
  /// within kStartStateFactor x max_yaw_rate(), and the speed each
  /// acceleration adds over a blend (|a| x blend_time) within the same bound.
  void check_start(const RobotState& start) const;

  /// The forward primitives, index = i_vz * |yaw_rates| + i_yaw (the yaw
  /// rate varies fastest, both in the order the config gives them).
  std::vector<MotionPrimitive> forward(const RobotState& start) const;
  /// The two turn-in-place fallbacks (v_x = v_z = 0): the one turning the way
  /// the robot already turns (left when yaw_rate >= 0) first, the other second.
  std::vector<MotionPrimitive> turn_in_place(const RobotState& start) const;
  /// The hover fallback: all commands zero (brakes from the current state).
  MotionPrimitive hover(const RobotState& start) const;

 private:
  PrimitiveLibraryConfig config_;
};

}  // namespace coexplore
