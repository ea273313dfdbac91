#pragma once
// Reading and writing the planner's YAML section, with strict keys: an
// unknown or mistyped key is an error, never silently ignored.
//
//   planning:
//     preset: paper_sim            # optional base: paper_sim (default) or paper_hw
//     planning_rate_hz: 1.0
//     mapping_rate_hz: 10.0
//     min_informative_score: 0.0
//     primitives:
//       v_max: 0.75                # m/s
//       yaw_rates: [-0.25, 0, 0.25]  # rad/s
//       vertical_speeds: [0]       # m/s
//       duration: 2.0              # s
//       blend_time: 0.5            # s
//       sample_step: 0.15          # m (capped at res / 2)
//       turn_yaw_rate: 0.25        # rad/s
//     collision:
//       robot_radius: 0.3          # m
//       safety_margin: 0.15        # m kept from blocking cells on top of the radius
//       unknown: blocked           # blocked | free
//       start_footprint_free: true
//
// Every key is optional; a missing key keeps the preset's value.

#include <string>
#include <string_view>

#include "coexplore/base/config_file.h"
#include "coexplore/planning/planner.h"

namespace coexplore {

/// Parses a planning section over the preset it names, or over
/// `default_preset` when it names none, and validates the result. Throws a
/// ConfigError naming the key for an unknown key, a wrong type or a bad value.
PlannerConfig planner_config_from_yaml(const ConfigSection& section, std::string_view default_preset = "paper_sim");
/// Parses a YAML document whose top level holds a `planning:` section.
PlannerConfig planner_config_from_yaml_string(const std::string& document);
/// The section's contents as YAML (every key written), so that parsing it as
/// a planning section gives `config` back.
std::string planner_config_to_yaml(const PlannerConfig& config);

}  // namespace coexplore
