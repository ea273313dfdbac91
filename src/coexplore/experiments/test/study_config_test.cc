// Study config files: the shipped configs load, mistakes are named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "coexplore/experiments/study_config.h"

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
  const StudyConfig quick = load_study_config(root / "configs/quick.yaml");
  EXPECT_EQ(quick.plan.environments.size(), 4u);
  EXPECT_EQ(quick.plan.objectives.size(), 3u);
  EXPECT_NE(quick.resolved, sim.resolved);
  EXPECT_FALSE(sim.trial.always_update_distance);
  EXPECT_TRUE(load_study_config(write_config("always", "trial: {always_update_distance: true}\n"))
                  .trial.always_update_distance);
}

TEST(StudyConfigTest, MistakesAreNamed) {
  const std::string f = (fs::temp_directory_path() / "coexplore_cfg_bad.yaml").string();
  auto message = [](const std::string& text) {
    try {
      load_study_config(write_config("bad", text));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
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

}  // namespace
}  // namespace coexplore
