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
  auto message = [](const std::string& text) {
    try {
      load_study_config(write_config("bad", text));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("study: {seeds: 3, colour: red}\n").find("colour"), std::string::npos);
  EXPECT_NE(message("studdy: {seeds: 3}\n").find("studdy"), std::string::npos);
  EXPECT_NE(message("study: {seeds: 0}\n").find("seeds"), std::string::npos);
  EXPECT_NE(message("study: {objectives: [oavi, nbv]}\n").find("nbv"), std::string::npos);
  EXPECT_NE(message("preset: paper_xx\n").find("paper_xx"), std::string::npos);
  EXPECT_NE(message("trial: {resolution: -1}\n").find("resolution"), std::string::npos);
  EXPECT_NE(message("trial: {always_update_distance: maybe}\n").find("always_update_distance"), std::string::npos);
}

}  // namespace
}  // namespace coexplore
