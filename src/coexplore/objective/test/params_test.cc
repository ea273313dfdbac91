// ObjectiveParams defaults, validation and the strict YAML section.
#include <gtest/gtest.h>

#include <cmath>

#include "coexplore/base/config_file.h"
#include "coexplore/map/occupancy_model.h"
#include "coexplore/objective/params.h"

namespace coexplore {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no error>";
}

ConfigSection objective(const std::string& text) { return ConfigSection::from_string(text, "objective"); }

TEST(ObjectiveParams, TableIDefaults) {
  const ObjectiveParams p;
  EXPECT_EQ(p.alpha_roi, 0.10);
  EXPECT_EQ(p.alpha_pa, 0.15);
  EXPECT_EQ(p.max_range, 5.0);
  EXPECT_DOUBLE_EQ(p.resolved_ray_spacing(0.3), 0.06);
  // Clamped cells are certain by default, at the map's bounds (OctoMap's by default).
  EXPECT_TRUE(p.clamped_cells_certain);
  const OccupancyModel m;
  EXPECT_NEAR(m.certain_free_log_odds(), std::log(0.1192 / 0.8808) + kClampLogOddsTolerance, 1e-15);
  EXPECT_NEAR(m.certain_occupied_log_odds(), std::log(0.971 / 0.029) - kClampLogOddsTolerance, 1e-15);
  EXPECT_NO_THROW(p.validate());
}

TEST(ObjectiveParams, ValidationNamesTheBadValue) {
  ObjectiveParams p;
  p.alpha_roi = -0.5;
  EXPECT_NE(error_of([&] { p.validate(); }).find("alpha_roi must be finite and non-negative, got -0.5"),
            std::string::npos);
  p = {};
  p.alpha_pa = -1;
  EXPECT_NE(error_of([&] { p.validate(); }).find("alpha_pa"), std::string::npos);
  p = {};
  p.range_sigma = -0.1;
  EXPECT_NE(error_of([&] { p.validate(); }).find("range_sigma must be positive, got -0.1"), std::string::npos);
  p = {};
  p.max_range = 0;
  EXPECT_NE(error_of([&] { p.validate(); }).find("max_range"), std::string::npos);
  p = {};
  p.csqmi_band_sigmas = INFINITY;
  EXPECT_NO_THROW(p.validate());
  EXPECT_NE(error_of([] { check_objective_name("csqmy"); }).find("unknown objective 'csqmy'"), std::string::npos);
  EXPECT_NO_THROW(check_objective_name("roi_csqmi"));
}

TEST(ObjectiveParams, ParsesYamlSection) {
  const ConfigSection n = objective(
      "alpha_roi: 0.2\nalpha_pa: 0.05\nrange_sigma: 0.05\ncsqmi_band_sigmas: .inf\n"
      "ray_spacing: 0.04\nmax_range: 2\nplanar_beams: 90\n"
      "clamped_cells_certain: false\n");
  const ObjectiveParams p = parse_objective_params(n);
  EXPECT_EQ(p.alpha_roi, 0.2);
  EXPECT_EQ(p.alpha_pa, 0.05);
  EXPECT_EQ(p.range_sigma, 0.05);
  EXPECT_TRUE(std::isinf(p.csqmi_band_sigmas));
  EXPECT_EQ(p.ray_spacing, 0.04);
  EXPECT_EQ(p.max_range, 2.0);
  EXPECT_EQ(p.planar_beams, 90);
  EXPECT_FALSE(p.clamped_cells_certain);
  // Missing section: defaults; a partial section keeps the other defaults.
  EXPECT_EQ(parse_objective_params(objective("")).alpha_pa, 0.15);
  EXPECT_EQ(parse_objective_params(objective("alpha_pa: 0.3")).alpha_roi, 0.10);
}

TEST(ObjectiveParams, YamlErrorsNameTheKeyOrValue) {
  EXPECT_NE(error_of([] { parse_objective_params(objective("alpha_ro: 0.2")); })
                .find("1: objective.alpha_ro: unknown key (allowed: alpha_roi, "),
            std::string::npos);
  EXPECT_EQ(error_of([] { parse_objective_params(objective("alpha_pa: 0.1\nalpha_roi: lots")); }),
            "2: objective.alpha_roi: expected a number, got 'lots'");
  EXPECT_EQ(error_of([] { parse_objective_params(objective("range_sigma: -1")); }),
            "objective: range_sigma must be positive, got -1");
  EXPECT_EQ(error_of([] { parse_objective_params(objective("clamped_cells_certain: maybe")); }),
            "1: objective.clamped_cells_certain: expected true or false, got 'maybe'");
  // The clamping bounds are the map's (robot.occupancy), not the objective's.
  EXPECT_NE(error_of([] { parse_objective_params(objective("clamp_p_max: 0.4")); }).find("objective.clamp_p_max: unknown key"),
            std::string::npos);
  EXPECT_EQ(error_of([] { parse_objective_params(objective("[1, 2]")); }),
            "1: objective: expected a map of settings, got a list");
}

}  // namespace
}  // namespace coexplore
