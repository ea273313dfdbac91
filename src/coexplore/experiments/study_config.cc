#include "coexplore/experiments/study_config.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "coexplore/base/config_file.h"
#include "coexplore/base/parse_util.h"
#include "coexplore/engine/config_yaml.h"
#include "coexplore/experiments/study_runner.h"
#include "coexplore/planning/planning_yaml.h"
#include "coexplore/sim/human_path.h"
#include "coexplore/sim/world.h"

namespace coexplore {
namespace {

std::vector<Eigen::Vector2d> parse_waypoints(const ConfigSection& s) {
  std::vector<Eigen::Vector2d> out;
  for (const std::vector<double>& w : s.as<std::vector<std::vector<double>>>()) {
    if (w.size() != 2 || !std::isfinite(w[0]) || !std::isfinite(w[1])) {
      s.fail("every waypoint must be [x, y], two finite numbers (m)");
    }
    out.emplace_back(w[0], w[1]);
  }
  return out;
}

// The human_path section: one walk for every environment (waypoints a list)
// or one per environment (waypoints a map from environment name to a list).
std::map<std::string, HumanWalk> parse_human_path_section(const ConfigSection& s,
                                                          const std::vector<std::string>& environments) {
  if (!s.present()) return {};
  s.check_keys({"frame", "waypoints", "speed", "yaw"});
  HumanWalk walk;
  walk.relative = s.one_of("frame", "world", {"world", "human"}) == "human";
  walk.speed = s.positive("speed", walk.speed);
  walk.yaw = s.choice("yaw", HeadYaw::kFollow, {{"follow", HeadYaw::kFollow}, {"fixed", HeadYaw::kFixed}});
  const ConfigSection points = s.child("waypoints");
  points.require_present();
  std::map<std::string, HumanWalk> walks;
  if (!points.node().IsMap()) {
    walk.waypoints = parse_waypoints(points);
    walks[""] = walk;
    return walks;
  }
  for (const auto& entry : points.node()) {
    const std::string env = entry.first.as<std::string>();
    const ConfigSection one = points.child(env);
    if (std::find(environments.begin(), environments.end(), env) == environments.end()) {
      one.fail("not an environment of the study");
    }
    walk.waypoints = parse_waypoints(one);
    walks[env] = walk;
  }
  for (const std::string& env : environments) {
    if (!walks.count(env)) points.fail(fmt::format("no walk for environment '{}' (give [] to keep it still)", env));
  }
  return walks;
}

// Every walk inside its world's box, checked here so that the error names
// the file and the key (the worlds are loaded only when there is a walk).
void check_walks_inside(const ConfigSection& s, const StudyConfig& c) {
  const ConfigSection points = s.child("waypoints");
  for (const std::string& env : c.plan.environments) {
    const HumanWalk& walk = c.trial.walk_for(env);
    if (walk.empty()) continue;
    const ConfigSection where = c.trial.human_walks.count(env) ? points.child(env) : points;
    where.checked([&] {
      const World world = load_world(c.world_source(env));
      HumanPath(walk, world.human_pose).check_inside(world.box);
    });
  }
}

// The `trial` section's keys, each with the TrialConfig field it sets: the
// one list the parser reads and the fingerprint records, so neither can miss
// a key the other has. `t` is a TrialConfig, const or not.
template <class Trial, class Visit>
void for_each_trial_key(Trial& t, Visit&& visit) {
  visit("resolution", t.resolution);
  visit("start_clearance", t.start_clearance);
  visit("robot_extra_downsample", t.robot_sim.extra_downsample);
  visit("robot_noise_stddev", t.robot_sim.noise_stddev);
  visit("human_noise_stddev", t.human_sim.noise_stddev);
  visit("always_update_distance", t.always_update_distance);
  visit("human_view_interval_s", t.human_view_interval_s);
}

nlohmann::json resolved_json(const StudyConfig& c, const std::string& yaml_text) {
  // The plan, the config document as written (canonical YAML dump) and the
  // engine's and simulator's settings as resolved (so a changed default is a
  // different study): two configs that read the same give the same
  // fingerprint. A world YAML counts by its content and its mesh's, not by
  // where it lies.
  nlohmann::json j = to_json(c.plan);
  j["config"] = yaml_text;
  j["planner"] = planner_config_to_yaml(c.trial.planner);
  j["engine"] = explorer_config_yaml(c.trial.explorer_config(World{}));  // sensors, models, objective
  for_each_trial_key(c.trial, [&](const char* key, const auto& value) { j["trial"][key] = value; });
  for (const auto& [key, file] : c.world_files) {
    const ConfigFile world(file);
    std::string content = io_detail::read_whole_file(file);
    const ConfigSection root = world.top_level();
    if (root.has("mesh")) {
      const std::filesystem::path mesh = world.folder() / root.get<std::string>("mesh", "");
      std::error_code ec;
      if (std::filesystem::is_regular_file(mesh, ec)) content += io_detail::read_whole_file(mesh);
    }
    j["worlds"][key] = fingerprint_of(content);
  }
  return j;
}

// The key of each `environments` entry: a built-in name as is, a world YAML
// (relative to the config's folder) by its world's name.
void resolve_environments(const ConfigSection& study, const std::filesystem::path& folder, StudyConfig& c) {
  const ConfigSection envs = study.child("environments");
  std::map<std::string, std::string> entry_of;  // key -> the entry that named it
  for (std::string& env : c.plan.environments) {
    const std::string entry = env;
    if (!is_builtin_world_name(entry)) {
      const std::filesystem::path file = std::filesystem::absolute(folder / entry).lexically_normal();
      std::error_code ec;
      if (!std::filesystem::is_regular_file(file, ec)) {
        envs.fail(fmt::format("'{}' is neither a built-in environment ({}) nor a world YAML ({} does not exist)",
                              entry, fmt::join(builtin_world_names(), ", "), file.string()));
      }
      env = envs.checked([&] { return world_name_of(ConfigFile(file)); });
      if (env.empty() || env == "." || env == ".." || env.find('/') != std::string::npos) {
        envs.fail(fmt::format("world '{}' of {} is not a folder name; set its 'name'", env, entry));
      }
      if (is_builtin_world_name(env)) {
        envs.fail(fmt::format("world '{}' of {} has a built-in environment's name; set another 'name'", env, entry));
      }
      c.world_files[env] = file;
    }
    if (const auto [it, fresh] = entry_of.emplace(env, entry); !fresh) {
      envs.fail(fmt::format("'{}' and '{}' are both the environment '{}'", it->second, entry, env));
    }
  }
}

}  // namespace

StudyConfig default_study_config() {
  StudyConfig c;
  // The paper's rooms are room_small_*: its obstacles in a 16 x 20 x 5 m room
  // inside the 30 x 30 x 10 m map box (DECISIONS.md, Ablation).
  c.plan.environments = {"room_small_single_wall", "room_small_two_walls", "room_small_multiple_obstacles", "cave"};
  c.plan.objectives = {"csqmi", "roi_csqmi", "oavi"};
  c.plan.seeds = 30;
  c.plan.duration_s = 600.0;
  c.trial.duration_s = c.plan.duration_s;
  c.trial.robot_sim.extra_downsample = 4;  // as configs/paper_sim.yaml: see study/test/trial_test.cc
  // The occupancy floor of the paper's curves: a fully seen free cell at
  // p_min = 0.07 keeps H = 0.37 bits, where the paper's hardware ROI curves end
  // (0.35-0.42 of their start; OctoMap's 0.1192 leaves 0.52); with p_miss 0.3
  // a free cell gets there in 4 misses (OctoMap's model: 5 to its floor).
  // The library's own default stays OctoMap's model (DECISIONS.md, Ablation).
  c.trial.robot.model.p_min = 0.07;
  c.trial.robot.model.p_miss = 0.3;
  c.trial.human = human_defaults_for(c.trial.robot, c.trial.human);  // the robot's clamping bounds
  c.trial.human.model.p_miss = 0.3;
  c.resolved = resolved_json(c, "");
  return c;
}

StudyConfig load_study_config(const std::filesystem::path& path) {
  ConfigFile file(path);
  StudyConfig c = default_study_config();
  const std::string preset = file.top_level().one_of("preset", "paper_sim", {"paper_sim", "paper_hw"});
  file.allow("preset");
  if (preset == "paper_hw") {
    c.trial = TrialConfig::PaperHw();
    c.plan.environments = {"arena"};
    c.plan.seeds = 1;
    c.plan.duration_s = c.trial.duration_s;
  }

  const ConfigSection study = file.section("study");
  study.check_keys({"environments", "objectives", "seeds", "first_seed", "duration_s"});
  c.plan.environments = study.get("environments", c.plan.environments);
  c.plan.objectives = study.get("objectives", c.plan.objectives);
  c.plan.seeds = study.get("seeds", c.plan.seeds);
  c.plan.first_seed = study.get("first_seed", c.plan.first_seed);
  c.plan.duration_s = study.get("duration_s", c.plan.duration_s);
  resolve_environments(study, file.folder(), c);
  study.checked([&] { c.plan.validate(); });
  study.child("objectives").checked([&] {
    for (const auto& o : c.plan.objectives) check_objective_name(o);
  });
  c.trial.duration_s = c.plan.duration_s;

  const ConfigSection trial = file.section("trial");
  std::vector<std::string_view> trial_keys;
  for_each_trial_key(c.trial, [&](const char* key, auto&) { trial_keys.emplace_back(key); });
  trial.check_keys(trial_keys);
  for_each_trial_key(c.trial, [&](const char* key, auto& value) { value = trial.get(key, value); });
  c.trial.human_walks = parse_human_path_section(file.section("human_path"), c.plan.environments);
  check_walks_inside(file.section("human_path"), c);

  c.trial.robot = parse_sensor_section(file.section("robot"), c.trial.robot);
  c.trial.human = parse_human_section(file.section("human"), human_defaults_for(c.trial.robot, c.trial.human));
  c.trial.robot_sim.no_return = c.trial.robot.no_return;
  c.trial.human_sim.no_return = c.trial.human.no_return;
  ObjectiveParams obj_defaults = c.trial.objective;
  obj_defaults.max_range = c.trial.robot.camera.max_range();
  c.trial.objective = parse_objective_params(file.section("objective"), obj_defaults);
  const ConfigSection planning = file.section("planning");
  if (planning.present()) c.trial.planner = planner_config_from_yaml(planning, preset);  // the file's preset is the base
  // Named by its key and line here; TrialConfig::validate holds the rule.
  if (const std::string problem = c.trial.view_interval_problem(); !problem.empty()) {
    trial.fail("human_view_interval_s", problem);
  }
  file.finish();
  file.top_level().checked([&] { c.trial.validate(); });
  c.resolved = resolved_json(c, YAML::Dump(file.root()));
  return c;
}

std::string StudyConfig::world_source(const std::string& key) const {
  const auto it = world_files.find(key);
  return it == world_files.end() ? key : it->second.string();
}

StudyConfig load_study_config_or_default(const std::optional<std::filesystem::path>& path) {
  return path ? load_study_config(*path) : default_study_config();
}

}  // namespace coexplore
