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
  EXPECT_EQ(error_of("study: {}\n").rfind(f + ":2: study: unknown top-level key (known: ", 0), 0u);
}

}  // namespace
}  // namespace coexplore
