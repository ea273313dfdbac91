#include "coexplore/engine/explorer_config.h"

#include "coexplore/planning/planning_yaml.h"

namespace coexplore {

void ExplorerConfig::validate() const {
  (void)map.grid.geometry();  // throws for an empty box or a bad resolution
  map.robot.model.validate();
  map.human.model.validate();
  objective.validate();
  planner.validate();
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

ExplorerConfig load_explorer_config(const std::filesystem::path& path) {
  return load_config_file(path, parse_explorer_config);
}

}  // namespace coexplore
