#pragma once
// A study config file: which trials (the `study` section) and how each runs
// (the `trial`, `robot`, `human`, `objective` and `planning` sections).
//
//   preset: paper_sim            # or paper_hw: the Table I base settings
//   study:
//     environments: [room_small_single_wall, room_small_two_walls, room_small_multiple_obstacles, cave]
//                                # or world YAMLs (sim/world.h), relative to this file
//     objectives: [csqmi, roi_csqmi, oavi]
//     seeds: 30                  # seeds first_seed .. first_seed + seeds - 1
//     first_seed: 0
//     duration_s: 600
//   trial:
//     resolution: 0.3            # 0: the world's own
//     start_clearance: 0.2
//     robot_extra_downsample: 1  # every e-th ray of the robot camera's image
//     always_update_distance: false  # eq. 1 even for objectives that never read it
//     robot_noise_stddev: 0.0
//     human_noise_stddev: 0.0
//     human_view_interval_s: 0  # seconds between the human's views; 0: the single view
//   human_path:                  # optional: the human walks (sim/human_path.h)
//     frame: world               # or human: waypoints x forward, y left of the start pose
//     waypoints: [[x, y], ...]   # or {environment: [[x, y], ...], ...} for each one
//     speed: 1.0                 # m/s
//     yaw: follow                # or fixed: the head keeps the start orientation
//   robot: {...}                 # io/config.h sensor section
//   human: {...}                 # ... plus fov_fraction
//   objective: {...}             # objective/params.h
//   planning: {...}              # planning/planning_yaml.h

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "coexplore/experiments/study_plan.h"
#include "coexplore/experiments/trial.h"

namespace coexplore {

struct StudyConfig {
  /// The trials; plan.environments holds each world's key: a built-in's name,
  /// or the name a world YAML gives (its file's stem by default). Trial
  /// folders, summaries and the report all go by the key.
  StudyPlan plan;
  TrialConfig trial;
  /// The world YAML (absolute path) of each key that is not a built-in world.
  std::map<std::string, std::filesystem::path> world_files;
  /// The plan, the config text, the resolved planner settings and a
  /// fingerprint of each world YAML with its mesh, as JSON: what a study
  /// folder's fingerprint covers.
  nlohmann::json resolved;

  /// What load_world takes for the world of `key`.
  std::string world_source(const std::string& key) const;
};

/// The built-in defaults (paper_sim) with every environment and objective, 30 seeds.
StudyConfig default_study_config();
/// Reads a study config (strict keys; errors name the file, section and key).
/// A world YAML in `environments` must exist, and its key must be a folder name
/// that no other environment or built-in world has.
StudyConfig load_study_config(const std::filesystem::path& path);
/// Reads `path` if given, otherwise the defaults.
StudyConfig load_study_config_or_default(const std::optional<std::filesystem::path>& path);

}  // namespace coexplore
