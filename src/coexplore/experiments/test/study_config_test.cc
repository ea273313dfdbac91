// Study config files: the shipped configs load, mistakes are named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "coexplore/experiments/study_config.h"
#include "coexplore/experiments/study_plan.h"
#include "coexplore/map/occupancy_model.h"
#include "coexplore/sim/world.h"

namespace coexplore {
namespace {
namespace fs = std::filesystem;

fs::path write_config(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("coexplore_cfg_" + name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

TEST(StudyConfigTest, ShippedConfigsLoad) {
  const fs::path root = COEXPLORE_SOURCE_DIR;
  const StudyConfig sim = load_study_config(root / "configs/paper_sim.yaml");
  EXPECT_EQ(sim.plan.trials().size(), 360u);
  EXPECT_EQ(sim.plan.duration_s, 600.0);
  EXPECT_EQ(sim.trial.planner.primitives.yaw_rates.size() * sim.trial.planner.primitives.vertical_speeds.size(), 21u);
  const StudyConfig hw = load_study_config(root / "configs/paper_hw.yaml");
  EXPECT_EQ(hw.plan.environments, std::vector<std::string>{"arena"});
  EXPECT_EQ(hw.plan.duration_s, 120.0);
  EXPECT_EQ(hw.plan.seeds, 10);
  EXPECT_DOUBLE_EQ(hw.trial.robot.camera.max_range(), 2.0);
  EXPECT_DOUBLE_EQ(hw.trial.human.fov_fraction, 0.3);
  EXPECT_EQ(hw.trial.planner.primitives.yaw_rates.size() * hw.trial.planner.primitives.vertical_speeds.size(), 15u);
  // configs/paper_sim.yaml is the study `coexplore study` runs without a config:
  // the same trials, sensors, models and planner as default_study_config().
  const StudyConfig builtin = default_study_config();
  for (const char* key : {"engine", "planner"}) EXPECT_EQ(sim.resolved.at(key), builtin.resolved.at(key)) << key;
  // The file writes Table I's 0.3 m cells; the default takes each world's
  // suggestion, which is 0.3 m in the study's four.
  nlohmann::json sim_trial = sim.resolved.at("trial"), builtin_trial = builtin.resolved.at("trial");
  EXPECT_EQ(sim_trial.at("resolution"), 0.3);
  EXPECT_EQ(builtin_trial.at("resolution"), 0.0);
  for (const std::string& env : builtin.plan.environments) EXPECT_EQ(load_world(env).resolution, 0.3) << env;
  sim_trial.erase("resolution");
  builtin_trial.erase("resolution");
  EXPECT_EQ(sim_trial, builtin_trial);
  EXPECT_EQ(to_json(sim.plan), to_json(builtin.plan));
  // The whole-box study keeps OctoMap's model and the rooms filling the map box.
  const StudyConfig whole_box = load_study_config(root / "configs/paper_sim_whole_box.yaml");
  EXPECT_EQ(whole_box.trial.robot.model.p_min, OccupancyModel().p_min);
  EXPECT_EQ(whole_box.trial.robot.model.p_miss, OccupancyModel().p_miss);
  EXPECT_EQ(whole_box.trial.human.model.p_miss, OccupancyModel().p_miss);
  EXPECT_EQ(whole_box.plan.environments, (std::vector<std::string>{"single_wall", "two_walls", "multiple_obstacles", "cave"}));
  // The fingerprint holds the resolved models, so a study folder of one does not resume as the other.
  ASSERT_TRUE(sim.resolved.contains("engine"));
  EXPECT_NE(sim.resolved["engine"], whole_box.resolved["engine"]);
  EXPECT_EQ(sim.trial.robot.model.p_min, 0.07);
  EXPECT_EQ(sim.trial.human.model.p_min, 0.07);  // the robot's clamping bounds
  EXPECT_EQ(sim.trial.human.model.p_miss, 0.3);
  const StudyConfig quick = load_study_config(root / "configs/quick.yaml");
  EXPECT_EQ(quick.plan.environments.size(), 4u);
  EXPECT_EQ(quick.plan.objectives.size(), 3u);
  EXPECT_NE(quick.resolved, sim.resolved);
  EXPECT_FALSE(sim.trial.always_update_distance);
  EXPECT_TRUE(load_study_config(write_config("always", "trial: {always_update_distance: true}\n"))
                  .trial.always_update_distance);
}

// Every key of the trial section is in the fingerprint with the value read,
// so a changed default of any of them makes a different study.
TEST(StudyConfigTest, TheFingerprintHoldsEveryTrialKey) {
  const StudyConfig c = load_study_config(write_config(
      "trial_keys",
      "trial: {resolution: 0.25, start_clearance: 0.5, robot_extra_downsample: 3, robot_noise_stddev: 0.02,\n"
      "        human_noise_stddev: 0.03, always_update_distance: true, human_view_interval_s: 0.5}\n"));
  const nlohmann::json& t = c.resolved.at("trial");
  EXPECT_EQ(t.size(), 7u);
  EXPECT_EQ(t.at("resolution"), 0.25);
  EXPECT_EQ(t.at("start_clearance"), 0.5);
  EXPECT_EQ(t.at("robot_extra_downsample"), 3);
  EXPECT_EQ(t.at("robot_noise_stddev"), 0.02);
  EXPECT_EQ(t.at("human_noise_stddev"), 0.03);
  EXPECT_EQ(t.at("always_update_distance"), true);
  EXPECT_EQ(t.at("human_view_interval_s"), 0.5);
  // The defaults are recorded too, not only the keys a file sets.
  EXPECT_EQ(default_study_config().resolved.at("trial").at("robot_extra_downsample"), 4);
}

// The error a config of `text` gives (written as coexplore_cfg_bad.yaml).
std::string message(const std::string& text) {
  try {
    load_study_config(write_config("bad", text));
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

TEST(StudyConfigTest, MistakesAreNamed) {
  const std::string f = (fs::temp_directory_path() / "coexplore_cfg_bad.yaml").string();
  EXPECT_EQ(message("study: {seeds: 3, colour: red}\n"),
            f + ":1: study.colour: unknown key (allowed: environments, objectives, seeds, first_seed, duration_s)");
  EXPECT_EQ(message("seed: 1\nstuddy: {seeds: 3}\n").rfind(f + ":1: seed: unknown top-level key (known: ", 0), 0u);
  EXPECT_EQ(message("study: {seeds: 0}\n"), f + ":1: study: study seeds must be >= 1, got 0");
  EXPECT_EQ(message("study:\n  objectives: [oavi, nbv]\n").rfind(f + ":2: study.objectives: unknown objective 'nbv'", 0),
            0u);
  EXPECT_EQ(message("preset: paper_xx\n"), f + ":1: preset: expected paper_sim or paper_hw, got 'paper_xx'");
  EXPECT_EQ(message("trial: {resolution: -1}\n"), f + ": trial resolution must be >= 0, got -1");
  EXPECT_EQ(message("trial:\n  always_update_distance: maybe\n"),
            f + ":2: trial.always_update_distance: expected true or false, got 'maybe'");
  EXPECT_EQ(message("study: {first_seed: -1}\n"), f + ":1: study.first_seed: expected an integer, got '-1'");
  EXPECT_EQ(message("planning: {primitives: {v_max: x}}\n"),
            f + ":1: planning.primitives.v_max: expected a number, got 'x'");
}

TEST(StudyConfigTest, TheFilesPresetIsThePlanningBase) {
  const StudyConfig hw = load_study_config(write_config("hw", "preset: paper_hw\nplanning: {planning_rate_hz: 1}\n"));
  EXPECT_EQ(hw.trial.planner.primitives.num_forward(), 15u);
}

TEST(StudyConfigTest, AMovingHumanWalksAndSendsViews) {
  const fs::path root = COEXPLORE_SOURCE_DIR;
  const StudyConfig moving = load_study_config(root / "configs/moving_human.yaml");
  EXPECT_EQ(moving.trial.human_view_interval_s, 30.0);
  EXPECT_EQ(moving.trial.human_walks.size(), 4u);
  const HumanWalk& cave = moving.trial.walk_for("cave");
  ASSERT_EQ(cave.waypoints.size(), 2u);
  EXPECT_EQ(cave.waypoints[1], Eigen::Vector2d(-1.5, -3));
  EXPECT_EQ(cave.speed, 0.05);
  EXPECT_FALSE(cave.relative);
  EXPECT_TRUE(moving.trial.walk_for("arena").empty());
  // The human's path is part of what a study folder's fingerprint covers.
  EXPECT_NE(moving.resolved, load_study_config(root / "configs/paper_sim.yaml").resolved);
  // One walk for every environment, relative to the human, head fixed.
  const StudyConfig one = load_study_config(write_config(
      "walk", "human_path: {frame: human, waypoints: [[1, 2], [3, 4]], speed: 0.5, yaw: fixed}\n"));
  EXPECT_EQ(one.trial.walk_for("two_walls").waypoints.size(), 2u);
  EXPECT_TRUE(one.trial.walk_for("anything").relative);
  EXPECT_EQ(one.trial.walk_for("cave").yaw, HeadYaw::kFixed);
  EXPECT_EQ(one.trial.human_view_interval_s, 0.0);  // the paper's single view
}

TEST(StudyConfigTest, HumanPathMistakesAreNamed) {
  const std::string envs = "study: {environments: [single_wall, cave]}\n";
  EXPECT_NE(message(envs + "human_path: {waypoints: {single_wall: [[1, 2]]}}\n")
                .find("human_path.waypoints: no walk for environment 'cave'"),
            std::string::npos);
  EXPECT_NE(message(envs + "human_path: {waypoints: {single_wall: [], cave: [], arena: []}}\n")
                .find("human_path.waypoints.arena: not an environment of the study"),
            std::string::npos);
  EXPECT_NE(message("human_path: {waypoints: [[1, 2, 3]]}\n").find("every waypoint must be [x, y]"),
            std::string::npos);
  EXPECT_NE(message("human_path: {waypoints: [[1, 2]], speed: 0}\n").find("human_path.speed"), std::string::npos);
  EXPECT_NE(message("human_path: {waypoints: [[1, 2]], yaw: sideways}\n").find("human_path.yaw"),
            std::string::npos);
  EXPECT_NE(message("human_path: {speed: 1}\n").find("human_path.waypoints: missing"), std::string::npos);
  EXPECT_NE(message("human_path: {waypoints: [[1, 2]], pace: 1}\n").find("pace: unknown key"), std::string::npos);
  EXPECT_NE(message("trial: {human_view_interval_s: -5}\n").find("trial.human_view_interval_s"),
            std::string::npos);
  // Inputs that would hang the trial: a view every nanosecond, a waypoint 1e9 m away.
  EXPECT_NE(message("trial: {human_view_interval_s: 1.0e-9}\n")
                .find("coexplore_cfg_bad.yaml:1: trial.human_view_interval_s: must be 0 (a single view) or at "
                      "least one mapping period (0.1 s), got 1e-09"),
            std::string::npos);
  EXPECT_NE(message("human_path: {waypoints: [[-4, -6.5], [1.0e9, 0]]}\n")
                .find("coexplore_cfg_bad.yaml:1: human_path.waypoints: waypoint 1 (1e+09, 0) at head height 1.85 lies "
                      "outside the world's box"),
            std::string::npos);
  EXPECT_NE(message(envs + "human_path: {waypoints: {single_wall: [], cave: [[1.0e9, 0]]}}\n")
                .find("human_path.waypoints.cave: waypoint 0"),
            std::string::npos);
}

// World YAMLs in `environments`: resolved against the config's folder, keyed
// by the world's name, each key unique and a folder name.
TEST(StudyConfigTest, WorldYamlsAreKeyedByTheirWorldsName) {
  const fs::path dir = fs::temp_directory_path() / "coexplore_cfg_worlds";
  fs::remove_all(dir);
  fs::create_directories(dir / "sub");
  auto write = [&](const fs::path& p, const std::string& text) { std::ofstream(dir / p) << text; };
  write("sub/named.yaml", "name: hall\nmesh: x.obj\n");
  write("sub/plain.yaml", "mesh: x.obj\n");
  write("sub/cave.yaml", "name: cave\n");
  write("sub/slash.yaml", "name: a/b\n");
  write("sub/hall2.yaml", "name: hall\n");
  write("ok.yaml", "study: {environments: [single_wall, sub/named.yaml, " + (dir / "sub/plain.yaml").string() + "]}\n");
  const StudyConfig c = load_study_config(dir / "ok.yaml");
  EXPECT_EQ(c.plan.environments, (std::vector<std::string>{"single_wall", "hall", "plain"}));
  EXPECT_EQ(c.world_source("single_wall"), "single_wall");
  EXPECT_EQ(c.world_source("hall"), (dir / "sub/named.yaml").string());
  EXPECT_EQ(c.world_source("plain"), (dir / "sub/plain.yaml").string());
  ASSERT_TRUE(c.resolved.contains("worlds"));
  EXPECT_EQ(c.resolved["worlds"].size(), 2u);
  // Only built-ins: the fingerprinted JSON is what it always was (no "worlds").
  EXPECT_FALSE(load_study_config(write_config("builtin", "study: {environments: [cave]}\n")).resolved.contains("worlds"));
  const std::string f = (dir / "bad.yaml").string();
  auto message = [&](const std::string& envs) {
    write("bad.yaml", "study:\n  environments: " + envs + "\n");
    try {
      load_study_config(dir / "bad.yaml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("[sub/none.yaml]"), f + ":2: study.environments: 'sub/none.yaml' is neither a built-in environment "
            "(single_wall, two_walls, multiple_obstacles, room_small_single_wall, room_small_two_walls, "
            "room_small_multiple_obstacles, cave, arena) nor a world YAML (" +
            (dir / "sub/none.yaml").string() + " does not exist)");
  EXPECT_EQ(message("[sub/cave.yaml]"), f + ":2: study.environments: world 'cave' of sub/cave.yaml has a built-in "
            "environment's name; set another 'name'");
  EXPECT_EQ(message("[sub/slash.yaml]"),
            f + ":2: study.environments: world 'a/b' of sub/slash.yaml is not a folder name; set its 'name'");
  EXPECT_EQ(message("[sub/named.yaml, sub/hall2.yaml]"),
            f + ":2: study.environments: 'sub/named.yaml' and 'sub/hall2.yaml' are both the environment 'hall'");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace coexplore
