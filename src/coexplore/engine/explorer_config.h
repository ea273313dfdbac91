#pragma once
// Everything the engine is built from, and its YAML sections: the map
// sections of io/config.h (grid, robot, human) plus `objective` and
// `planning`, all optional but the grid.

#include <filesystem>

#include "coexplore/base/config_file.h"
#include "coexplore/io/config.h"
#include "coexplore/objective/params.h"
#include "coexplore/planning/planner.h"

namespace coexplore {

/// The engine's settings. The map's occupancy model and eq. 1's d_max come
/// from the robot sensor (the robot builds the map); the human sensor shares
/// its clamping bounds, and the objective's range is the robot's.
struct ExplorerConfig {
  MapConfig map;
  ObjectiveParams objective;
  PlannerConfig planner = PlannerConfig::PaperSim();
  /// Keep eq. 1's distance update when the objective never reads the distance
  /// (CSQMI, ROI-CSQMI). Off by default: skipping it changes no score and no
  /// motion, only the time taken.
  bool always_update_distance = false;

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// Reads the grid, robot, human, objective and planning sections of `file`
/// (errors name the file, section and key). Does not call file.finish().
ExplorerConfig parse_explorer_config(ConfigFile& file);

/// A file holding only those sections: parse_explorer_config + finish().
ExplorerConfig load_explorer_config(const std::filesystem::path& path);

}  // namespace coexplore
