// The bundled example (examples/simple_scene): fuse it as `coexplore map` does
// and check the result against the scene that make_scene.py built.
#include <gtest/gtest.h>

#include <fstream>

#include "coexplore/experiments/map_fusion.h"
#include "coexplore/io/map_writers.h"
#include "coexplore/io/point_cloud.h"
#include "coexplore/map/roi_frustum.h"
#include "coexplore/base/test/test_util.h"

namespace coexplore {
namespace {
namespace fs = std::filesystem;
const fs::path kScene = fs::path(COEXPLORE_SOURCE_DIR) / "examples/simple_scene";

MapConfig scene_config() { return load_map_config(kScene / "config.yaml"); }

TEST(SimpleScene, HumanObservationMatchesTheScene) {
  const MapConfig config = scene_config();
  const ObservationSpec human = read_observation_file(kScene / "human.yaml");
  const FusedMap map = fuse_observations(config, human, {});
  const GridGeometry& g = map.grid().geometry();

  // ROI: cells with centres in the 40% frustum out to 10 m, which the grid holds
  // entirely, so the count is the frustum volume over the cell volume.
  const RoiFrustum frustum(config.human.camera, human.world_from_sensor, 10.0, 0.4);
  const double expect = frustum.measure() / std::pow(g.resolution(), 3);
  const MapCounts c = map.grid().counts();
  EXPECT_NEAR(double(c.roi), expect, 0.05 * expect);

  // Wall at x = 6.15 (a plane of cell centres): every occupied cell beyond 5 m
  // lies on it, and the visible wall (9 m x 3 m minus the box's shadow) is covered.
  int64_t wall = 0, box = 0;
  for (int64_t i = 0; i < map.grid().num_cells(); ++i) {
    if (map.grid().state(i) != CellState::kOccupied) continue;
    const Eigen::Vector3d p = g.center(i);
    if (p.x() > 5.0 && p.z() > 0.3) {  // above the floor layer
      EXPECT_NEAR(p.x(), 6.15, 1e-9) << "occupied cell off the wall plane at " << p.transpose();
      EXPECT_LE(std::abs(p.y()), 4.5 + g.resolution());
      EXPECT_LE(p.z(), 3.0 + g.resolution());
      ++wall;
    } else if (p.x() > 3.2 && p.x() < 4.5 && std::abs(p.y()) < 0.9 && p.z() > 0.0) {
      ++box;
    }
  }
  EXPECT_GT(wall, 250);  // 30 x 10 wall cells, about 25 of them in the box's shadow
  EXPECT_LE(wall, 300);
  EXPECT_GT(box, 10);    // the box's front face (4 x 4 cells) and top
  // Behind the wall (where every sight line crosses it) nothing is observed.
  for (int64_t i = 0; i < map.grid().num_cells(); ++i) {
    const Eigen::Vector3d p = g.center(i);
    if (p.x() > 6.3 && std::abs(p.y()) < 4.2 && p.z() < 2.5) {
      EXPECT_FALSE(map.grid().observed(i));
    }
  }
  EXPECT_EQ(map.explorer->stats()["skipped_nonfinite"], 0);
  // One ray per point of the cloud (all finite, none within min range), counted
  // from the file rather than remembered (README: 15492).
  const PointCloud cloud = read_point_cloud(human.cloud);
  int64_t usable = 0;
  for (const Eigen::Vector3f& p : cloud.points) usable += p.allFinite() && p.norm() >= config.human.camera.min_range();
  EXPECT_EQ(usable, int64_t(cloud.points.size()));
  EXPECT_EQ(map.observations.at(0).report.rays, usable);
}

TEST(SimpleScene, OutputsWrittenAndMapBtLoads) {
  testing::TempDir dir;
  const MapConfig config = scene_config();
  const FusedMap map = fuse_observations(config, read_observation_file(kScene / "human.yaml"),
                                         {read_observation_file(kScene / "robot.yaml")});
  write_map_outputs(map, dir / "out");
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary((dir / "out/map.bt").string()));
  int64_t occupied = 0, free = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const double n = std::pow(2.0, 3 * (tree.getTreeDepth() - it.getDepth()));  // pruned leaves hold several cells
    (tree.isNodeOccupied(*it) ? occupied : free) += int64_t(n);
  }
  const MapCounts c = map.grid().counts();
  EXPECT_EQ(occupied, c.occupied);
  EXPECT_EQ(free, c.free);
  std::ifstream in(dir / "out/stats.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"unknown", "free", "occupied", "roi", "map_entropy_bits", "roi_entropy_bits"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["roi"], c.roi);
  EXPECT_EQ(j, map.explorer->stats());  // the engine's stats are the job's
  EXPECT_EQ(j["observations"], 2);
  EXPECT_GT(j["robot_frames"]["no_return"].get<int64_t>(), 0);  // robot sees past 5 m
  EXPECT_EQ(read_ply(dir / "out/cells.ply").points.size(), size_t(c.occupied + c.roi - j["roi_occupied"].get<int64_t>()));
}

TEST(SimpleScene, NanPointsAreSkippedAndCounted) {
  testing::TempDir dir;
  PointCloud cloud = read_ply(kScene / "human_cloud.ply");
  cloud.points.insert(cloud.points.begin() + 10, 3, Eigen::Vector3f(NAN, 0, 1));
  write_ply(dir / "c.ply", cloud.points, PlyFormat::kBinaryLittleEndian);
  testing::write_text(dir / "h.yaml", testing::read_text(kScene / "human.yaml"));
  std::string y = testing::read_text(dir / "h.yaml");
  y.replace(y.find("human_cloud.ply"), 15, "c.ply");
  testing::write_text(dir / "h.yaml", y);
  const MapConfig config = scene_config();
  const FusedMap with_nan = fuse_observations(config, read_observation_file(dir / "h.yaml"), {});
  const FusedMap clean = fuse_observations(config, read_observation_file(kScene / "human.yaml"), {});
  EXPECT_EQ(with_nan.explorer->stats()["skipped_nonfinite"], 3);
  EXPECT_EQ(with_nan.observations.at(0).report.skipped_nonfinite, 3);
  EXPECT_EQ(with_nan.observations.at(0).points, clean.observations.at(0).points);
  EXPECT_EQ(with_nan.grid().counts().occupied, clean.grid().counts().occupied);
  EXPECT_DOUBLE_EQ(with_nan.grid().map_entropy_bits(), clean.grid().map_entropy_bits());
}

TEST(SimpleScene, RoleMismatchAndNoPartialOutput) {
  testing::TempDir dir;
  const MapConfig config = scene_config();
  EXPECT_THROW(fuse_observations(config, read_observation_file(kScene / "robot.yaml"), {}), std::invalid_argument);
  testing::write_text(dir / "h.yaml", "pose: {position: [0, 0, 1], orientation: [1, 0, 0, 0]}\ncloud: gone.ply\n");
  EXPECT_THROW(fuse_observations(config, read_observation_file(dir / "h.yaml"), {}), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace coexplore

namespace coexplore {
namespace {

// A robot range other than the default 5 m (paper_hw's 2 m) is fused as
// configured: the engine's one range follows the robot sensor.
TEST(SimpleScene, ShortRangeRobotFuses) {
  MapConfig config = scene_config();
  config.robot.camera = DepthCamera::D455(2.0, config.robot.camera.downsample());
  const FusedMap map = fuse_observations(config, read_observation_file(kScene / "human.yaml"),
                                         {read_observation_file(kScene / "robot.yaml")});
  EXPECT_EQ(map.observations.size(), 2u);
  EXPECT_EQ(map.explorer->stats()["robot_frames"]["frames"], 1);
}

}  // namespace
}  // namespace coexplore
