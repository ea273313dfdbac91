#include "coexplore/engine/explorer_config.h"

#include <fmt/format.h>

#include "coexplore/planning/planning_yaml.h"

namespace coexplore {

void ExplorerConfig::validate() const {
  (void)map.grid.geometry();  // throws for an empty box or a bad resolution
  map.robot.model.validate();
  map.human.model.validate();
  if (!map.human.model.same_clamping(map.robot.model)) {
    throw std::invalid_argument(fmt::format(
        "human.occupancy: p_min {} and p_max {} must equal robot.occupancy's ({}, {}): the map has one clamping range",
        map.human.model.p_min, map.human.model.p_max, map.robot.model.p_min, map.robot.model.p_max));
  }
  objective.validate();
  planner.validate();
  // One range: the rays a viewpoint casts and d_max of eq. 1 and of OAVI's
  // proximity term are all the robot sensor's range (METHOD.md §3, §6).
  if (objective.max_range != map.robot.camera.max_range()) {
    throw std::invalid_argument(fmt::format(
        "objective.max_range ({} m) must equal robot.max_range ({} m): rays, eq. 1 and OAVI share the robot's range",
        objective.max_range, map.robot.camera.max_range()));
  }
}

ExplorerConfig parse_explorer_config(ConfigFile& file) {
  ExplorerConfig c;
  c.map = parse_map_config(file);
  ObjectiveParams defaults = c.objective;
  defaults.max_range = c.map.robot.camera.max_range();  // the robot's range unless the section says otherwise
  c.objective = parse_objective_params(file.section("objective"), defaults);
  const ConfigSection planning = file.section("planning");
  if (planning.present()) c.planner = planner_config_from_yaml(planning);
  file.top_level().checked([&] { c.validate(); });
  return c;
}

void finish_explorer_config(ConfigFile& file) {
  for (std::string_view s : kExplorerConfigSections) file.allow(s);
  file.finish();
}

ExplorerConfig load_explorer_config(const std::filesystem::path& path) {
  ConfigFile file(path);
  ExplorerConfig c = parse_explorer_config(file);
  finish_explorer_config(file);
  return c;
}

}  // namespace coexplore
