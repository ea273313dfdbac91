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
  with_file_context(file.path(), [&] {
    ObjectiveParams defaults = c.objective;
    defaults.max_range = c.map.robot.camera.max_range();  // the robot's range unless the section says otherwise
    c.objective = parse_objective_params(file.section("objective"), defaults);
    const YAML::Node planning = file.section("planning");
    if (!planning.IsNull()) c.planner = planner_config_from_yaml(planning);
    c.validate();
  });
  return c;
}

ExplorerConfig load_explorer_config(const std::filesystem::path& path) {
  ConfigFile file(path);
  ExplorerConfig c = parse_explorer_config(file);
  file.finish();
  return c;
}

}  // namespace coexplore
