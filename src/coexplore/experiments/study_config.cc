#include "coexplore/experiments/study_config.h"

#include <fmt/format.h>

#include "coexplore/base/yaml_util.h"
#include "coexplore/planning/planning_yaml.h"
#include "coexplore/sim/world.h"

namespace coexplore {
namespace {

nlohmann::json resolved_json(const StudyConfig& c, const std::string& yaml_text) {
  // The plan, the config document as written (canonical YAML dump) and the
  // planner as resolved (so a changed default is a different study): two
  // configs that read the same give the same fingerprint.
  nlohmann::json j = to_json(c.plan);
  j["config"] = yaml_text;
  j["planner"] = planner_config_to_yaml(c.trial.planner);
  return j;
}

}  // namespace

StudyConfig default_study_config() {
  StudyConfig c;
  c.plan.environments = {"single_wall", "two_walls", "multiple_obstacles", "cave"};
  c.plan.objectives = {"csqmi", "roi_csqmi", "oavi"};
  c.plan.seeds = 30;
  c.plan.duration_s = 600.0;
  c.trial.duration_s = c.plan.duration_s;
  c.trial.robot_sim.extra_downsample = 4;  // as configs/paper_sim.yaml: see study/test/trial_test.cc
  c.resolved = resolved_json(c, "");
  return c;
}

StudyConfig load_study_config(const std::filesystem::path& path) {
  ConfigFile file(path);
  StudyConfig c = default_study_config();
  const YAML::Node preset_node = file.section("preset");
  std::string preset = "paper_sim";
  if (preset_node && !preset_node.IsNull()) {
    const std::string name = yaml_as<std::string>(preset_node, "", "preset");
    preset = name;
    if (name == "paper_hw") {
      c.trial = TrialConfig::PaperHw();
      c.plan.environments = {"arena"};
      c.plan.seeds = 1;
      c.plan.duration_s = c.trial.duration_s;
    } else if (name != "paper_sim") {
      throw std::invalid_argument(
          fmt::format("{}: unknown preset '{}' (expected paper_sim or paper_hw)", path.string(), name));
    }
  }
  try {
    const YAML::Node study = file.section("study");
    check_keys(study, "study", {"environments", "objectives", "seeds", "first_seed", "duration_s"});
    c.plan.environments = get_or(study, "study", "environments", c.plan.environments);
    c.plan.objectives = get_or(study, "study", "objectives", c.plan.objectives);
    c.plan.seeds = get_or(study, "study", "seeds", c.plan.seeds);
    c.plan.first_seed = get_or(study, "study", "first_seed", c.plan.first_seed);
    c.plan.duration_s = get_or(study, "study", "duration_s", c.plan.duration_s);
    c.plan.validate();
    for (const auto& o : c.plan.objectives) check_objective_name(o);
    c.trial.duration_s = c.plan.duration_s;

    const YAML::Node trial = file.section("trial");
    check_keys(trial, "trial", {"resolution", "start_clearance", "robot_extra_downsample",
                                "robot_noise_stddev", "human_noise_stddev", "always_update_distance"});
    c.trial.resolution = get_or(trial, "trial", "resolution", c.trial.resolution);
    c.trial.start_clearance = get_or(trial, "trial", "start_clearance", c.trial.start_clearance);
    c.trial.always_update_distance =
        get_or(trial, "trial", "always_update_distance", c.trial.always_update_distance);
    c.trial.robot_sim.extra_downsample =
        get_or(trial, "trial", "robot_extra_downsample", c.trial.robot_sim.extra_downsample);
    c.trial.robot_sim.noise_stddev = get_or(trial, "trial", "robot_noise_stddev", c.trial.robot_sim.noise_stddev);
    c.trial.human_sim.noise_stddev = get_or(trial, "trial", "human_noise_stddev", c.trial.human_sim.noise_stddev);

    c.trial.robot = parse_sensor_section(file.section("robot"), "robot", c.trial.robot);
    c.trial.human = parse_human_section(file.section("human"), "human", human_defaults_for(c.trial.robot, c.trial.human));
    c.trial.robot_sim.no_return = c.trial.robot.no_return;
    c.trial.human_sim.no_return = c.trial.human.no_return;
    ObjectiveParams obj_defaults = c.trial.objective;
    obj_defaults.max_range = c.trial.robot.camera.max_range();
    c.trial.objective = parse_objective_params(file.section("objective"), obj_defaults);
    const YAML::Node planning = file.section("planning");
    if (planning && !planning.IsNull()) {
      YAML::Node p = YAML::Clone(planning);
      if (p.IsMap() && !p["preset"]) p["preset"] = preset;  // the file's preset is the base
      c.trial.planner = planner_config_from_yaml(p);
    }
    file.finish();
    c.trial.validate();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    if (msg.rfind(path.string(), 0) == 0) throw;
    throw std::invalid_argument(fmt::format("{}: {}", path.string(), msg));
  }
  c.resolved = resolved_json(c, YAML::Dump(file.root()));
  return c;
}

StudyConfig load_study_config_or_default(const std::optional<std::filesystem::path>& path) {
  return path ? load_study_config(*path) : default_study_config();
}

}  // namespace coexplore
