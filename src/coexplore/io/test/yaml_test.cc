#include <gtest/gtest.h>

#include "coexplore/io/config.h"
#include "coexplore/io/observation.h"
#include "coexplore/io/pose_yaml.h"
#include "coexplore/base/yaml_util.h"
#include "coexplore/sensor/frames.h"
#include "coexplore/base/test/test_util.h"

namespace coexplore {
namespace {
using testing::expect_error;
using testing::TempDir;
using testing::write_text;

TEST(PoseYaml, ListAndMapQuaternionsNormalised) {
  const auto a = parse_pose(YAML::Load("{position: [1, 2, 3], orientation: [2, 0, 0, 2]}"), "pose");
  const Eigen::Matrix3d expect = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(a.linear().isApprox(expect, 1e-12));
  EXPECT_EQ(a.translation(), Eigen::Vector3d(1, 2, 3));
  const auto b = parse_pose(YAML::Load("{position: [1, 2, 3], orientation: {w: 0.5, x: 0, y: 0, z: 0.5}}"), "pose");
  EXPECT_TRUE(b.isApprox(a, 1e-12));
  const auto c = parse_pose(YAML::Load("{position: [0, 0, 1], orientation: [1, 0, 0, 0], frame: body}"), "pose");
  EXPECT_TRUE(c.linear().isApprox(body_R_camera()));
}

TEST(PoseYaml, Errors) {
  expect_error<std::invalid_argument>([] { parse_pose(YAML::Load("{position: [0,0,0], orientation: [0,0,0,0]}"), "pose"); },
                                      "zero norm");
  expect_error<std::invalid_argument>([] { parse_pose(YAML::Load("{position: [0,0], orientation: [1,0,0,0]}"), "pose"); },
                                      "pose.position");
  expect_error<std::invalid_argument>([] { parse_pose(YAML::Load("{position: [0,0,0], orientation: [1,0,0]}"), "pose"); },
                                      "got 3 values");
  expect_error<std::invalid_argument>([] { parse_pose(YAML::Load("{position: [0,0,0]}"), "pose"); },
                                      "pose.orientation: missing");
  expect_error<std::invalid_argument>(
      [] { parse_pose(YAML::Load("{position: [0,0,0], orientation: [1,0,0,0], scale: 2}"), "pose"); },
      "unknown key 'scale' in section 'pose'");
  expect_error<std::invalid_argument>(
      [] { parse_pose(YAML::Load("{position: [a,0,0], orientation: [1,0,0,0]}"), "pose"); }, "expected a number");
  expect_error<std::invalid_argument>(
      [] { parse_pose(YAML::Load("{position: [0,0,0], orientation: {w: 1, x: 0, y: 0}}"), "pose"); },
      "pose.orientation.z: missing");
  TempDir dir;
  write_text(dir / "p.yaml", "position: [0, 0, 0]\norientation: [0, 0, 0, 0]\n");
  expect_error<std::invalid_argument>([&] { read_pose_file(dir / "p.yaml"); }, "p.yaml: pose.orientation");
  write_text(dir / "s.yaml", "position: [0, 0, 0\n");
  expect_error<std::runtime_error>([&] { read_pose_file(dir / "s.yaml"); }, "YAML syntax error");
  expect_error<std::runtime_error>([&] { read_pose_file(dir / "none.yaml"); }, "no such file");
}

TEST(PoseYaml, RoundTrip) {
  Eigen::Isometry3d t = camera_pose_from_yaw({1, -2, 0.5}, 0.7);
  EXPECT_TRUE(parse_pose(pose_to_yaml(t), "pose").isApprox(t, 1e-12));
}

const char* kConfig = R"(
grid: {min: [-1, -2, 0], max: [5, 2, 3], resolution: 0.25}
robot: {max_range: 4, downsample: 3, no_return: max_range, occupancy: {p_hit: 0.8}}
human: {camera: {width: 64, height: 48, hfov_deg: 90, vfov_deg: 60}, fov_fraction: 0.3, max_range: 6}
)";

TEST(Config, ParsesSectionsOverDefaults) {
  TempDir dir;
  write_text(dir / "c.yaml", kConfig);
  const MapConfig c = load_map_config(dir / "c.yaml");
  EXPECT_EQ(c.grid.resolution, 0.25);
  EXPECT_EQ(c.grid.geometry().dims(), CellIndex(24, 16, 12));
  EXPECT_EQ(c.robot.camera.max_range(), 4.0);
  EXPECT_EQ(c.robot.camera.downsample(), 3);
  EXPECT_EQ(c.robot.camera.intrinsics().width, 848);  // D455 default kept
  EXPECT_EQ(c.robot.no_return, NoReturnPolicy::kMaxRange);
  EXPECT_EQ(c.robot.model.p_hit, 0.8);
  EXPECT_EQ(c.robot.model.p_miss, 0.4);
  EXPECT_EQ(c.human.fov_fraction, 0.3);
  EXPECT_EQ(c.human.camera.intrinsics().width, 64);
  EXPECT_NEAR(c.human.camera.hfov(), M_PI / 2, 1e-9);
  EXPECT_EQ(c.human.camera.max_range(), 6.0);
  EXPECT_EQ(c.human.camera.downsample(), 4);  // Table I default
}

TEST(Config, TableIDefaults) {
  TempDir dir;
  write_text(dir / "c.yaml", "grid: {min: [0, 0, 0], max: [1, 1, 1]}\n");
  const MapConfig c = load_map_config(dir / "c.yaml");
  EXPECT_EQ(c.grid.resolution, 0.3);
  EXPECT_EQ(c.robot.camera.max_range(), 5.0);
  EXPECT_EQ(c.robot.camera.downsample(), 2);
  EXPECT_EQ(c.human.camera.max_range(), 10.0);
  EXPECT_EQ(c.human.camera.downsample(), 4);
  EXPECT_EQ(c.human.fov_fraction, 0.4);
  EXPECT_EQ(c.human.camera.intrinsics().height, 480);
}

TEST(Config, StrictKeysAndBadValues) {
  TempDir dir;
  auto fails = [&](const std::string& text, const std::string& needle) {
    write_text(dir / "c.yaml", text);
    expect_error<std::invalid_argument>([&] { load_map_config(dir / "c.yaml"); }, needle);
  };
  const std::string grid = "grid: {min: [0, 0, 0], max: [1, 1, 1]}\n";
  fails(grid + "robot: {max_rnage: 3}\n", "unknown key 'max_rnage' in section 'robot'");
  fails(grid + "human: {occupancy: {p_hot: 0.7}}\n", "unknown key 'p_hot' in section 'human.occupancy'");
  fails(grid + "planner: {}\n", "unknown top-level key 'planner'");
  fails("grid: {min: [0, 0, 0], max: [1, 1, 1], resolution: 0}\n", "grid.resolution: must be a positive");
  fails("grid: {min: [0, 0, 0], max: [1, -1, 1]}\n", "min 0 must be below max -1 on axis y");
  fails("robot: {}\n", "section 'grid' is missing");
  fails(grid + "human: {fov_fraction: 1.5}\n", "human.fov_fraction: must be in (0, 1]");
  fails(grid + "robot: {camera: kinect}\n", "unknown camera model 'kinect'");
  fails(grid + "robot: {camera: {width: 10, height: 10, fx: 5, hfov_deg: 60}}\n", "not both");
  fails(grid + "robot: {no_return: zero}\n", "robot.no_return");
  fails(grid + "robot: {occupancy: {p_hit: 0.3}}\n", "robot.occupancy");
  fails(grid + "robot: {downsample: 1.5}\n", "robot.downsample: expected an integer");
  fails(grid + "robot: {min_range: 6}\n", "min_range 6 must be in");
  // Every message names the file.
  fails(grid + "robot: {max_rnage: 3}\n", "c.yaml: ");
}

TEST(Config, OtherLayersAddSections) {
  TempDir dir;
  write_text(dir / "c.yaml", std::string(kConfig) + "planning: {rate_hz: 1, primitives: 21}\n");
  ConfigFile file(dir / "c.yaml");
  parse_map_config(file);
  EXPECT_THROW(file.finish(), std::invalid_argument);  // nobody read `planning` yet
  const YAML::Node p = file.section("planning");
  check_keys(p, "planning", {"rate_hz", "primitives"});
  EXPECT_EQ(get_or(p, "planning", "primitives", 15), 21);
  EXPECT_EQ(get_or(p, "planning", "horizon", 2.5), 2.5);
  EXPECT_NO_THROW(file.finish());
  expect_error<std::invalid_argument>([&] { check_keys(p, "planning", {"rate_hz"}); },
                                      "unknown key 'primitives' in section 'planning'");
}

TEST(Observation, ResolvesPathsAndPoseFile) {
  TempDir dir;
  std::filesystem::create_directories(dir / "obs");
  write_text(dir / "obs/pose.yaml", "position: [1, 0, 0]\norientation: [1, 0, 0, 0]\n");
  write_text(dir / "obs/h.yaml", "sensor: human\npose: pose.yaml\ncloud: data/scan.pcd\n");
  const ObservationSpec s = read_observation_file(dir / "obs/h.yaml");
  EXPECT_EQ(s.sensor, "human");
  EXPECT_EQ(s.cloud, dir / "obs/data/scan.pcd");
  EXPECT_EQ(s.world_from_sensor.translation(), Eigen::Vector3d(1, 0, 0));
  write_text(dir / "obs/r.yaml", "pose: {position: [0, 0, 0], orientation: [1, 0, 0, 0]}\ndepth: d.png\ndepth_scale: 0.0005\n");
  const ObservationSpec r = read_observation_file(dir / "obs/r.yaml");
  EXPECT_EQ(r.depth, dir / "obs/d.png");
  EXPECT_EQ(r.depth_scale, 0.0005);
  EXPECT_TRUE(r.sensor.empty());
}

TEST(Observation, Errors) {
  TempDir dir;
  auto fails = [&](const std::string& text, const std::string& needle) {
    write_text(dir / "o.yaml", text);
    expect_error<std::invalid_argument>([&] { read_observation_file(dir / "o.yaml"); }, needle);
  };
  const std::string pose = "pose: {position: [0, 0, 0], orientation: [1, 0, 0, 0]}\n";
  fails(pose, "exactly one of 'cloud' and 'depth' (neither");
  fails(pose + "cloud: a.ply\ndepth: b.png\n", "(both given)");
  fails(pose + "cloud: a.ply\ncolour: red\n", "unknown key 'colour'");
  fails("cloud: a.ply\n", "pose: missing");
  fails(pose + "cloud: a.ply\nsensor: dog\n", "sensor: must be human or robot");
  fails(pose + "depth: a.png\ndepth_scale: -1\n", "depth_scale: must be a positive");
  fails("pose: {position: [0, 0, 0], orientation: [0, 0, 0, 0]}\ncloud: a.ply\n", "zero norm");
}

TEST(Observation, CloudToWorldDropsCloseKeepsNan) {
  TempDir dir;
  write_text(dir / "c.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
             "0 0 2\n0 0 0.05\nnan 0 0\n");
  write_text(dir / "o.yaml", "pose: {position: [1, 2, 3], orientation: [1, 0, 0, 0], frame: body}\ncloud: c.ply\n");
  const ObservationScan scan = load_observation_scan(read_observation_file(dir / "o.yaml"), default_robot_sensor());
  ASSERT_EQ(scan.points.size(), 2u);
  EXPECT_TRUE(scan.points[1].hasNaN());
  EXPECT_TRUE(scan.points[0].isApprox(Eigen::Vector3f(3, 2, 3)));  // camera z = body x
  EXPECT_EQ(scan.nonfinite, 1);
  EXPECT_EQ(scan.below_min_range, 1);
  EXPECT_EQ(scan.origin, Eigen::Vector3d(1, 2, 3));
}

}  // namespace
}  // namespace coexplore
