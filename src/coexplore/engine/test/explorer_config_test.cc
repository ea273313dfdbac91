// The engine's config file: map, objective and planning sections on one
// ConfigFile, every mistake in the one format.
#include <gtest/gtest.h>

#include "coexplore/base/test/test_util.h"
#include "coexplore/engine/explorer_config.h"

namespace coexplore {
namespace {
using testing::TempDir;
using testing::write_text;

const char* kGrid = "grid: {min: [0, 0, 0], max: [6, 6, 3], resolution: 0.3}\n";

TEST(ExplorerConfigFile, ReadsEverySection) {
  TempDir dir;
  write_text(dir / "e.yaml", std::string(kGrid) +
                                 "robot: {max_range: 4}\n"
                                 "objective: {alpha_pa: 0.2}\n"
                                 "planning: {preset: paper_hw}\n");
  const ExplorerConfig c = load_explorer_config(dir / "e.yaml");
  EXPECT_EQ(c.objective.alpha_pa, 0.2);
  EXPECT_EQ(c.objective.max_range, 4.0);  // the robot's range unless the section says otherwise
  EXPECT_EQ(c.planner.primitives.num_forward(), 15u);
}

TEST(ExplorerConfigFile, MistakesNameFileLineAndKey) {
  TempDir dir;
  const std::string f = (dir / "e.yaml").string();
  auto error_of = [&](const std::string& text) {
    write_text(f, std::string(kGrid) + text);
    try {
      load_explorer_config(f);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("objective:\n  alpha_pa: 0.2\n  alpha: 1\n").rfind(f + ":4: objective.alpha: unknown key", 0), 0u);
  EXPECT_EQ(error_of("planning:\n  mapping_rate_hz: [10]\n"),
            f + ":3: planning.mapping_rate_hz: expected a number, got a list");
  EXPECT_EQ(error_of("objective: {max_range: 0}\n"), f + ":2: objective: max_range must be positive, got 0");
  EXPECT_EQ(error_of("objective: {}\nrepaly: {objective: oavi}\n"),
            f + ":3: repaly: unknown top-level key (known: grid, human, objective, planning, replay, robot, sim, study)");
}

TEST(ExplorerConfigFile, AcceptsEveryCommandsSectionsUnread) {
  // One file serves `coexplore map`, `coexplore replay`, Python and ROS: the
  // sections the engine does not read are accepted as they are.
  TempDir dir;
  std::string text = kGrid;
  for (std::string_view s : kExplorerConfigSections) {
    if (s != "grid" && s != "replay") text += std::string(s) + ": {}\n";
  }
  write_text(dir / "e.yaml", text + "replay: {objective: best, whatever: 1}\n");
  EXPECT_NO_THROW(load_explorer_config(dir / "e.yaml"));
  // A caller that reads a section of its own still gets the unknown-key check.
  write_text(dir / "f.yaml", std::string(kGrid) + "mine: {}\nextra: 1\n");
  ConfigFile file(dir / "f.yaml");
  (void)parse_explorer_config(file);
  (void)file.section("mine");
  try {
    finish_explorer_config(file);
    ADD_FAILURE() << "extra accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind((dir / "f.yaml").string() + ":3: extra: unknown top-level key", 0), 0u);
  }
}

}  // namespace
}  // namespace coexplore
