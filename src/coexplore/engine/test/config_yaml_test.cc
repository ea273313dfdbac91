// Writing an engine config as YAML and reading it back gives the same config.
#include "coexplore/engine/config_yaml.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace coexplore {
namespace {

ExplorerConfig reread(const ExplorerConfig& c) {
  ConfigFile file = ConfigFile::from_string(explorer_config_yaml(c));
  ExplorerConfig out = parse_explorer_config(file);
  file.finish();
  return out;
}

void expect_same_sensor(const SensorConfig& a, const SensorConfig& b) {
  const Intrinsics &ka = a.camera.intrinsics(), &kb = b.camera.intrinsics();
  EXPECT_EQ(ka.width, kb.width);
  EXPECT_EQ(ka.height, kb.height);
  EXPECT_EQ(ka.fx, kb.fx);
  EXPECT_EQ(ka.fy, kb.fy);
  EXPECT_EQ(ka.cx, kb.cx);
  EXPECT_EQ(ka.cy, kb.cy);
  EXPECT_EQ(a.camera.min_range(), b.camera.min_range());
  EXPECT_EQ(a.camera.max_range(), b.camera.max_range());
  EXPECT_EQ(a.camera.downsample(), b.camera.downsample());
  EXPECT_EQ(a.model.p_hit, b.model.p_hit);
  EXPECT_EQ(a.model.p_miss, b.model.p_miss);
  EXPECT_EQ(a.model.p_min, b.model.p_min);
  EXPECT_EQ(a.model.p_max, b.model.p_max);
  EXPECT_EQ(a.no_return, b.no_return);
}

TEST(ConfigYaml, EveryValueRoundTripsBitForBit) {
  ExplorerConfig c;
  c.map.grid.min = {-15.000000000000002, -1.0 / 3.0, 0.1};
  c.map.grid.max = {15, 2.0 / 3.0, 10};
  c.map.grid.resolution = 0.30000000000000004;
  c.map.robot.camera = DepthCamera::FromFov(107, 61, 1.3, 0.9, 0.123456789, 5.0, 3);
  c.map.robot.no_return = NoReturnPolicy::kMaxRange;
  c.map.robot.model.p_hit = 0.71234567890123;
  c.map.human.camera = DepthCamera::D455(10.0, 4);
  c.map.human.fov_fraction = 0.1 + 0.2;
  c.objective.alpha_roi = 1.0 / 7.0;
  c.objective.csqmi_band_sigmas = std::numeric_limits<double>::infinity();
  c.objective.planar_beams = 33;
  c.objective.clamped_cells_certain = false;
  c.planner.planning_rate_hz = 2.0;
  c.planner.primitives.v_max = 0.4;
  c.validate();
  const ExplorerConfig r = reread(c);
  EXPECT_EQ(r.map.grid.min, c.map.grid.min);
  EXPECT_EQ(r.map.grid.max, c.map.grid.max);
  EXPECT_EQ(r.map.grid.resolution, c.map.grid.resolution);
  expect_same_sensor(r.map.robot, c.map.robot);
  expect_same_sensor(r.map.human, c.map.human);
  EXPECT_EQ(r.map.human.fov_fraction, c.map.human.fov_fraction);
  EXPECT_EQ(r.objective.alpha_roi, c.objective.alpha_roi);
  EXPECT_EQ(r.objective.alpha_pa, c.objective.alpha_pa);
  EXPECT_EQ(r.objective.range_sigma, c.objective.range_sigma);
  EXPECT_TRUE(std::isinf(r.objective.csqmi_band_sigmas));
  EXPECT_EQ(r.objective.ray_spacing, c.objective.ray_spacing);
  EXPECT_EQ(r.objective.max_range, c.objective.max_range);
  EXPECT_EQ(r.objective.planar_beams, 33);
  EXPECT_FALSE(r.objective.clamped_cells_certain);
  EXPECT_EQ(r.planner.planning_rate_hz, 2.0);
  EXPECT_EQ(r.planner.primitives.v_max, 0.4);
  // The text is a fixed point: writing what was read gives the same text.
  EXPECT_EQ(explorer_config_yaml(r), explorer_config_yaml(c));
}

TEST(ConfigYaml, TheDefaultsRoundTrip) {
  ExplorerConfig c;
  c.map.grid.min = {0, 0, 0};
  c.map.grid.max = {3, 3, 3};
  const ExplorerConfig r = reread(c);
  expect_same_sensor(r.map.robot, c.map.robot);
  expect_same_sensor(r.map.human, c.map.human);
  EXPECT_EQ(r.objective.csqmi_band_sigmas, c.objective.csqmi_band_sigmas);
  EXPECT_EQ(explorer_config_yaml(r), explorer_config_yaml(c));
}

}  // namespace
}  // namespace coexplore
