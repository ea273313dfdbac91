#include "coexplore/planning/planning_yaml.h"

#include <gtest/gtest.h>

namespace coexplore {
namespace {

void expect_error_mentioning(const std::string& doc, const std::string& word) {
  try {
    planner_config_from_yaml_string(doc);
    ADD_FAILURE() << "no exception for:\n" << doc;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

TEST(PlanningYaml, EmptySectionIsPaperSim) {
  const PlannerConfig c = planner_config_from_yaml(ConfigSection::from_string("", "planning"));
  EXPECT_EQ(c.primitives.num_forward(), 21u);
  EXPECT_DOUBLE_EQ(c.planning_rate_hz, 1.0);
}

TEST(PlanningYaml, ReadsEveryKey) {
  const PlannerConfig c = planner_config_from_yaml_string(R"(
planning:
  preset: paper_hw
  planning_rate_hz: 2
  mapping_rate_hz: 20
  min_informative_score: 0.5
  when_uninformative: turn
  primitives:
    v_max: 0.5
    yaw_rates: [-0.2, 0, 0.2]
    vertical_speeds: [0]
    duration: 3
    blend_time: 0.25
    sample_step: 0.05
    turn_yaw_rate: 0.4
  collision:
    robot_radius: 0.2
    safety_margin: 0.05
    unknown: free
    start_footprint_free: false
)");
  EXPECT_DOUBLE_EQ(c.planning_rate_hz, 2);
  EXPECT_DOUBLE_EQ(c.mapping_rate_hz, 20);
  EXPECT_DOUBLE_EQ(c.min_informative_score, 0.5);
  EXPECT_EQ(c.when_uninformative, UninformativePolicy::kTurn);
  EXPECT_DOUBLE_EQ(c.primitives.v_max, 0.5);
  EXPECT_EQ(c.primitives.yaw_rates, (std::vector<double>{-0.2, 0, 0.2}));
  EXPECT_EQ(c.primitives.vertical_speeds, (std::vector<double>{0}));
  EXPECT_DOUBLE_EQ(c.primitives.duration, 3);
  EXPECT_DOUBLE_EQ(c.primitives.blend_time, 0.25);
  EXPECT_DOUBLE_EQ(c.primitives.sample_step, 0.05);
  EXPECT_DOUBLE_EQ(c.primitives.turn_yaw_rate, 0.4);
  EXPECT_DOUBLE_EQ(c.collision.robot_radius, 0.2);
  EXPECT_DOUBLE_EQ(c.collision.safety_margin, 0.05);
  EXPECT_EQ(c.collision.unknown, UnknownPolicy::kFree);
  EXPECT_FALSE(c.collision.start_footprint_free);
}

TEST(PlanningYaml, PresetHwKeepsItsValues) {
  const PlannerConfig c = planner_config_from_yaml_string("planning: {preset: paper_hw}");
  EXPECT_EQ(c.primitives.num_forward(), 15u);
  EXPECT_DOUBLE_EQ(c.primitives.v_max, 0.40);
}

TEST(PlanningYaml, RoundTrip) {
  PlannerConfig c = PlannerConfig::PaperHw();
  c.primitives.yaw_rates = {-0.1, 0.0, 0.1 / 3};
  c.collision.unknown = UnknownPolicy::kFree;
  c.planning_rate_hz = 1.5;
  c.when_uninformative = UninformativePolicy::kTurn;
  const PlannerConfig d = planner_config_from_yaml(ConfigSection::from_string(planner_config_to_yaml(c), "planning"));
  EXPECT_EQ(d.primitives.yaw_rates, c.primitives.yaw_rates);
  EXPECT_EQ(d.primitives.vertical_speeds, c.primitives.vertical_speeds);
  EXPECT_EQ(d.primitives.v_max, c.primitives.v_max);
  EXPECT_EQ(d.primitives.sample_step, c.primitives.sample_step);
  EXPECT_EQ(d.collision.robot_radius, c.collision.robot_radius);
  EXPECT_EQ(d.collision.safety_margin, c.collision.safety_margin);
  EXPECT_EQ(d.collision.unknown, c.collision.unknown);
  EXPECT_EQ(d.planning_rate_hz, c.planning_rate_hz);
  EXPECT_EQ(d.when_uninformative, c.when_uninformative);
  // Every policy survives the round trip.
  for (UninformativePolicy p : {UninformativePolicy::kStraight, UninformativePolicy::kTurn,
                                UninformativePolicy::kTowardRoi, UninformativePolicy::kArgmax}) {
    c.when_uninformative = p;
    EXPECT_EQ(planner_config_from_yaml(ConfigSection::from_string(planner_config_to_yaml(c), "planning"))
                  .when_uninformative,
              p);
  }
}

TEST(PlanningYaml, StrictKeysAndValues) {
  expect_error_mentioning("planning: {planing_rate_hz: 1}",
                          "1: planning.planing_rate_hz: unknown key (allowed: preset, planning_rate_hz, ");
  expect_error_mentioning("planning:\n  when_uninformative: wander",
                          "2: planning.when_uninformative: expected straight, turn, toward_roi or argmax, got 'wander'");
  expect_error_mentioning("planning: {primitives: {vmax: 1}}", "1: planning.primitives.vmax: unknown key");
  expect_error_mentioning("planning: {collision: {radius: 1}}", "1: planning.collision.radius: unknown key");
  expect_error_mentioning("planning:\n  primitives:\n    v_max: fast",
                          "3: planning.primitives.v_max: expected a number, got 'fast'");
  expect_error_mentioning("planning:\n  primitives:\n    v_max: 0", "2: planning.primitives: primitives.v_max");
  expect_error_mentioning("planning: {primitives: {yaw_rates: []}}", "1: planning.primitives: primitives.yaw_rates");
  expect_error_mentioning("planning: {primitives: {yaw_rates: [0, x]}}",
                          "1: planning.primitives.yaw_rates: expected a number, got 'x'");
  expect_error_mentioning("planning: {primitives: {duration: -1}}", "duration");
  expect_error_mentioning("planning: {collision: {unknown: maybe}}",
                          "1: planning.collision.unknown: expected blocked or free, got 'maybe'");
  expect_error_mentioning("planning: {collision: {safety_margin: -0.1}}",
                          "1: planning.collision: collision.safety_margin must be finite and >= 0");
  expect_error_mentioning("planning: {preset: paper_x}",
                          "1: planning.preset: expected paper_sim or paper_hw, got 'paper_x'");
  expect_error_mentioning("planning: {primitives: 3}", "1: planning.primitives: expected a map of settings, got '3'");
  expect_error_mentioning("other: {}", "planning: missing (required)");
  expect_error_mentioning("planning: [", "1: YAML syntax error: ");
}

TEST(PlanningYaml, DefaultPresetIsTheBaseUnlessTheSectionNamesOne) {
  const ConfigSection hw = ConfigSection::from_string("planning_rate_hz: 1", "planning");
  EXPECT_EQ(planner_config_from_yaml(hw, "paper_hw").primitives.num_forward(), 15u);
  const ConfigSection sim = ConfigSection::from_string("preset: paper_sim", "planning");
  EXPECT_EQ(planner_config_from_yaml(sim, "paper_hw").primitives.num_forward(), 21u);
}

}  // namespace
}  // namespace coexplore
