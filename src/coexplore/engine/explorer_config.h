#pragma once
// Everything the engine is built from, and its YAML sections: the map
// sections of io/config.h (grid, robot, human) plus `objective` and
// `planning`, all optional but the grid. The same file also carries the
// sections of the engine's clients (kExplorerConfigSections); every command
// that takes an engine config reads it through load_explorer_config, or
// parse_explorer_config + its own sections + finish_explorer_config.

#include <filesystem>
#include <string_view>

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
  /// Drop a frame's NaN/inf points (counted in stats()'s skipped_nonfinite)
  /// instead of refusing the frame: the holes of an organised cloud read from
  /// a file (`coexplore map`). Off by default: a live sensor's points are finite.
  bool skip_nonfinite_points = false;

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// Reads the grid, robot, human, objective and planning sections of `file`
/// (errors name the file, section and key). Does not call file.finish().
ExplorerConfig parse_explorer_config(ConfigFile& file);

/// Every top-level section an engine config file may hold. Each command that
/// takes such a file (`coexplore map`, `coexplore replay`, Python's
/// load_config, the ROS nodes) accepts all of them, so that one file serves
/// them all (a recording's config.yaml maps as well as it replays); each
/// command checks the sections it reads and accepts the others unread.
inline constexpr std::string_view kExplorerConfigSections[] = {
    "grid",      "robot", "human",  // the map (io/config.h), read by every command
    "objective", "planning",        // the objective and the planner
    "replay",                       // coexplore replay's options (experiments/replay.h)
    "sim",       "study",           // read by none; accepted so that the files carrying them keep loading
};

/// Rejects the first top-level key of `file` that is no section of
/// kExplorerConfigSections: "FILE:LINE: key: unknown top-level key (known: ...)".
/// Call once every section the caller reads has been read.
void finish_explorer_config(ConfigFile& file);

/// An engine config file: parse_explorer_config + finish_explorer_config (the
/// clients' sections are accepted unread).
ExplorerConfig load_explorer_config(const std::filesystem::path& path);

}  // namespace coexplore
