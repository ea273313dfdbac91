#include <gtest/gtest.h>

#include "coexplore/io/config.h"
#include "coexplore/io/observation.h"
#include "coexplore/io/pose_yaml.h"
#include "coexplore/base/config_file.h"
#include "coexplore/sensor/frames.h"
#include "coexplore/base/test/test_util.h"

namespace coexplore {
namespace {
using testing::expect_error;
using testing::TempDir;
using testing::write_text;

Eigen::Isometry3d pose_of(const std::string& text) { return parse_pose(ConfigSection::from_string(text, "pose")); }

TEST(PoseYaml, ListAndMapQuaternionsNormalised) {
  const auto a = pose_of("{position: [1, 2, 3], orientation: [2, 0, 0, 2]}");
  const Eigen::Matrix3d expect = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(a.linear().isApprox(expect, 1e-12));
  EXPECT_EQ(a.translation(), Eigen::Vector3d(1, 2, 3));
  const auto b = pose_of("{position: [1, 2, 3], orientation: {w: 0.5, x: 0, y: 0, z: 0.5}}");
  EXPECT_TRUE(b.isApprox(a, 1e-12));
  const auto c = pose_of("{position: [0, 0, 1], orientation: [1, 0, 0, 0], frame: body}");
  EXPECT_TRUE(c.linear().isApprox(body_R_camera()));
}

TEST(PoseYaml, Errors) {
  using E = std::invalid_argument;
  expect_error<E>([] { pose_of("{position: [0,0,0], orientation: [0,0,0,0]}"); },
                  "1: pose.orientation: quaternion [0, 0, 0, 0] has zero norm");
  expect_error<E>([] { pose_of("{position: [0,0], orientation: [1,0,0,0]}"); },
                  "1: pose.position: expected a list of 3 values, got 2");
  expect_error<E>([] { pose_of("{position: [0,0,0], orientation: [1,0,0]}"); },
                  "1: pose.orientation: expected a list of 4 values, got 3");
  expect_error<E>([] { pose_of("{position: [0,0,0]}"); }, "pose.orientation: missing (required)");
  expect_error<E>([] { pose_of("{position: [0,0,0], orientation: [1,0,0,0], scale: 2}"); },
                  "1: pose.scale: unknown key (allowed: position, orientation, frame)");
  expect_error<E>([] { pose_of("{position: [a,0,0], orientation: [1,0,0,0]}"); },
                  "1: pose.position: expected a number, got 'a'");
  expect_error<E>([] { pose_of("{position: [0,0,0], orientation: {w: 1, x: 0, y: 0}}"); },
                  "1: pose.orientation.z: missing (required)");
  expect_error<E>([] { pose_of("{position: [0,0,0], orientation: 1}"); },
                  "1: pose.orientation: expected [qw, qx, qy, qz] or {w, x, y, z}");
  expect_error<E>([] { pose_of("{position: [0,0,0], orientation: [1,0,0,0], frame: world}"); },
                  "1: pose.frame: expected camera or body, got 'world'");
  TempDir dir;
  const std::string p = (dir / "p.yaml").string();
  write_text(p, "position: [0, 0, 0]\norientation: [0, 0, 0, 0]\n");
  expect_error<E>([&] { read_pose_file(p); }, p + ":2: orientation: quaternion [0, 0, 0, 0] has zero norm");
  write_text(dir / "s.yaml", "position: [0, 0, 0\n");
  expect_error<E>([&] { read_pose_file(dir / "s.yaml"); }, "s.yaml:1: YAML syntax error: ");
  expect_error<E>([&] { read_pose_file(dir / "none.yaml"); }, "none.yaml: no such file");
}

TEST(PoseYaml, RoundTrip) {
  Eigen::Isometry3d t = camera_pose_from_yaw({1, -2, 0.5}, 0.7);
  EXPECT_TRUE(parse_pose(ConfigSection(pose_to_yaml(t), "pose", "", 0)).isApprox(t, 1e-12));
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
  EXPECT_FALSE(c.human.fov_fraction_of_area);
  EXPECT_EQ(c.human.fov_fraction_per_side(), 0.4);
  EXPECT_EQ(c.human.camera.intrinsics().height, 480);
}

// Writes `text` as the map config `c` and expects loading it to fail with `needle`.
void expect_config_error(const std::string& c, const std::string& text, const std::string& needle) {
  write_text(c, text);
  expect_error<std::invalid_argument>([&] { load_map_config(c); }, needle);
}

// "FoV percentage" as a share of the area: the central sqrt(p) of each side.
TEST(Config, FovFractionOfTheArea) {
  TempDir dir;
  write_text(dir / "c.yaml", "grid: {min: [0, 0, 0], max: [1, 1, 1]}\nhuman: {fov_fraction: 0.25, fov_fraction_of: area}\n");
  const MapConfig c = load_map_config(dir / "c.yaml");
  EXPECT_TRUE(c.human.fov_fraction_of_area);
  EXPECT_EQ(c.human.fov_fraction_per_side(), 0.5);
  write_text(dir / "c.yaml", "grid: {min: [0, 0, 0], max: [1, 1, 1]}\nhuman: {fov_fraction_of: sides}\n");
  EXPECT_EQ(load_map_config(dir / "c.yaml").human.fov_fraction_per_side(), 0.4);
  expect_config_error((dir / "c.yaml").string(), "grid: {min: [0, 0, 0], max: [1, 1, 1]}\nhuman: {fov_fraction_of: volume}\n",
                      "human.fov_fraction_of: expected sides or area, got 'volume'");
}

TEST(Config, StrictKeysAndBadValues) {
  TempDir dir;
  const std::string c = (dir / "c.yaml").string();
  auto fails = [&](const std::string& text, const std::string& needle) { expect_config_error(c, text, needle); };
  const std::string grid = "grid: {min: [0, 0, 0], max: [1, 1, 1]}\n";
  fails(grid + "robot: {max_rnage: 3}\n", c + ":2: robot.max_rnage: unknown key (allowed: camera, min_range, ");
  fails(grid + "human:\n  occupancy: {p_hot: 0.7}\n", c + ":3: human.occupancy.p_hot: unknown key");
  fails(grid + "planner: {}\n", c + ":2: planner: unknown top-level key (known: grid, human, robot)");
  fails("grid: {min: [0, 0, 0], max: [1, 1, 1], resolution: 0}\n",
        c + ":1: grid.resolution: must be a positive number, got 0");
  fails("grid: {min: [0, 0, 0], max: [1, -1, 1]}\n", c + ":1: grid: min 0 must be below max -1 on axis y");
  fails("robot: {}\n", c + ": grid: missing (required: min, max and optionally resolution)");
  fails(grid + "human: {fov_fraction: 1.5}\n", c + ":2: human.fov_fraction: must be in (0, 1], got 1.5");
  fails(grid + "robot: {camera: kinect}\n", c + ":2: robot.camera: unknown camera model 'kinect'");
  fails(grid + "robot: {camera: {width: 10, height: 10, fx: 5, hfov_deg: 60}}\n",
        c + ":2: robot.camera: give either fx, fy, cx, cy or hfov_deg, vfov_deg (not both)");
  fails(grid + "robot: {camera: {width: 0, height: 10, hfov_deg: 60, vfov_deg: 40}}\n",
        c + ":2: robot.camera: camera size must be positive");
  fails(grid + "robot: {no_return: zero}\n", c + ":2: robot.no_return: expected ignore or max_range, got 'zero'");
  fails(grid + "robot:\n  occupancy: {p_hit: 0.3}\n", c + ":3: robot.occupancy: p_hit must exceed 0.5, got 0.3");
  fails(grid + "robot: {downsample: 1.5}\n", c + ":2: robot.downsample: expected an integer, got '1.5'");
  fails(grid + "robot: {min_range: 6}\n", c + ":2: robot.min_range: must be in [0, max_range) = [0, 5), got 6");
}

// Grids too large for memory: the count is computed without wrapping and the
// message gives the cells, the size in GB, the file and the key.
TEST(Config, OversizedGridsSayHowLarge) {
  TempDir dir;
  const std::string c = (dir / "c.yaml").string();
  auto fails = [&](const std::string& text, const std::string& needle) { expect_config_error(c, text, needle); };
  fails("grid: {min: [0, 0, 0], max: [1000000, 1000000, 1000000], resolution: 0.01}\n",
        c + ":1: grid: grid of 100000000 x 100000000 x 100000000 cells of 0.01 m has 1e+24 cells (9e+15 GB), "
            "more than the limit of 2^31");
  fails("grid: {min: [0, 0, 0], max: [2097152, 2097152, 2097152], resolution: 1}\n",
        "2097152 x 2097152 x 2097152 cells of 1 m has 9.223e+18 cells (8.301e+10 GB)");
  fails("grid: {min: [0, 0, 0], max: [4194304, 4194304, 4194304], resolution: 1}\n",
        "has 7.379e+19 cells (6.641e+11 GB)");
  fails("grid:\n  min: [0, 0, 0]\n  max: [1e300, 1, 1]\n  resolution: 1e-300\n", c + ":1: grid: grid of ");
  // The limit itself is a valid grid (its geometry; not allocated here).
  write_text(c, "grid: {min: [0, 0, 0], max: [2048, 1024, 1024], resolution: 1}\n");
  EXPECT_EQ(load_map_config(c).grid.geometry().num_cells(), int64_t{1} << 31);
  write_text(c, "grid: {min: [0, 0, 0], max: [2048, 1024, 1025], resolution: 1}\n");
  EXPECT_THROW(load_map_config(c), std::invalid_argument);
}

TEST(Config, OtherLayersAddSections) {
  TempDir dir;
  write_text(dir / "c.yaml", std::string(kConfig) + "planning: {rate_hz: 1, primitives: 21}\n");
  ConfigFile file(dir / "c.yaml");
  parse_map_config(file);
  EXPECT_THROW(file.finish(), std::invalid_argument);  // nobody read `planning` yet
  const ConfigSection p = file.section("planning");
  p.check_keys({"rate_hz", "primitives"});
  EXPECT_EQ(p.get("primitives", 15), 21);
  EXPECT_EQ(p.get("horizon", 2.5), 2.5);
  EXPECT_NO_THROW(file.finish());
  expect_error<std::invalid_argument>([&] { p.check_keys({"rate_hz"}); },
                                      "c.yaml:5: planning.primitives: unknown key (allowed: rate_hz)");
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
  const std::string o = (dir / "o.yaml").string();
  auto fails = [&](const std::string& text, const std::string& needle) {
    write_text(o, text);
    expect_error<std::invalid_argument>([&] { read_observation_file(o); }, needle);
  };
  const std::string pose = "pose: {position: [0, 0, 0], orientation: [1, 0, 0, 0]}\n";
  fails(pose, o + ": give exactly one of 'cloud' and 'depth' (neither given)");
  fails(pose + "cloud: a.ply\ndepth: b.png\n", "(both given)");
  fails(pose + "cloud: a.ply\ncolour: red\n", o + ":3: colour: unknown key (allowed: sensor, pose, ");
  fails("cloud: a.ply\n", o + ": pose: missing (required)");
  fails(pose + "cloud: a.ply\nsensor: dog\n", o + ":3: sensor: expected human or robot, got 'dog'");
  fails(pose + "depth: a.png\ndepth_scale: -1\n", o + ":3: depth_scale: must be positive, at most 1 m per unit, got -1");
  fails(pose + "depth: a.png\ndepth_scale: 2\n", o + ":3: depth_scale: must be positive, at most 1 m per unit, got 2");
  fails(pose + "cloud: a.ply\ndepth_scale: 1\n", o + ":3: depth_scale: only meaningful with 'depth'");
  fails("cloud: a.ply\npose: {position: [0, 0, 0], orientation: [0, 0, 0, 0]}\n",
        o + ":2: pose.orientation: quaternion [0, 0, 0, 0] has zero norm");
  // A pose file's errors name the pose file.
  write_text(dir / "bad_pose.yaml", "position: [0, 0, 0]\norientation: [1, 0, 0]\n");
  fails("pose: bad_pose.yaml\ncloud: a.ply\n", "bad_pose.yaml:2: orientation: expected a list of 4 values, got 3");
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
