#include "coexplore/io/map_writers.h"

#include <gtest/gtest.h>

#include <random>

#include "coexplore/base/test/test_util.h"

namespace coexplore {
namespace {
using testing::TempDir;

// A grid with a random mix of unknown, free and occupied cells and an ROI box.
OccupancyGrid random_grid(uint64_t seed) {
  OccupancyGrid grid(GridGeometry({-1.2, 0.0, -0.6}, {1.8, 2.4, 0.9}, 0.3));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> l(-2.0f, 3.5f);
  for (int64_t i = 0; i < grid.num_cells(); ++i) {
    if (rng() % 3 != 0) grid.set_log_odds(i, l(rng));
    if (grid.geometry().cell(i).x() < 4) grid.set_roi(i, true);
  }
  // A block of free cells big enough to be pruned into one octree node.
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 4; x < 6; ++x) grid.set_log_odds(grid.geometry().linear({x, y, z}), -1.0f);
  return grid;
}

TEST(OctomapBt, RoundTripThroughReadBinary) {
  TempDir dir;
  const OccupancyGrid grid = random_grid(7);
  write_octomap_bt(dir / "m.bt", grid);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary((dir / "m.bt").string()));
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.3);
  int64_t checked = 0;
  for (int64_t i = 0; i < grid.num_cells(); ++i) {
    const Eigen::Vector3d c = grid.geometry().center(i);
    const octomap::OcTreeNode* n = tree.search(c.x(), c.y(), c.z());
    if (!grid.observed(i)) {
      EXPECT_EQ(n, nullptr) << "unknown cell " << i << " present in the tree";
      continue;
    }
    ASSERT_NE(n, nullptr) << "observed cell " << i << " missing";
    EXPECT_EQ(tree.isNodeOccupied(n), grid.state(i) == CellState::kOccupied) << i;
    ++checked;
  }
  EXPECT_GT(checked, grid.num_cells() / 2);
  // Log-odds survive in the in-memory tree (the .bt keeps only binary states).
  const auto mem = to_octree(grid);
  for (int64_t i = 0; i < grid.num_cells(); ++i) {
    if (!grid.observed(i)) continue;
    const Eigen::Vector3d c = grid.geometry().center(i);
    EXPECT_NEAR(mem->search(c.x(), c.y(), c.z())->getLogOdds(), grid.log_odds(i), 1e-6);
  }
}

TEST(CellsPly, OccupiedAndRoiColouredApart) {
  TempDir dir;
  const OccupancyGrid grid = random_grid(3);
  int64_t expect = 0;
  for (int64_t i = 0; i < grid.num_cells(); ++i) expect += grid.roi(i) || grid.state(i) == CellState::kOccupied;
  for (PlyFormat f : {PlyFormat::kAscii, PlyFormat::kBinaryLittleEndian}) {
    write_cells_ply(dir / "c.ply", grid, f);
    const PointCloud cloud = read_ply(dir / "c.ply");  // our reader skips the colours
    ASSERT_EQ(int64_t(cloud.points.size()), expect);
    for (const auto& p : cloud.points) {
      const int64_t i = grid.geometry().linear(grid.geometry().cell_of(p.cast<double>()));
      EXPECT_TRUE(grid.roi(i) || grid.state(i) == CellState::kOccupied);
    }
  }
  const std::string text = testing::read_text(dir / "c.ply");
  EXPECT_NE(text.find("property uchar red"), std::string::npos);
}

TEST(StatsJson, KeysAndValues) {
  const OccupancyGrid grid = random_grid(5);
  const nlohmann::json j = map_stats_json(grid);
  const MapCounts c = grid.counts();
  EXPECT_EQ(j["unknown"], c.unknown);
  EXPECT_EQ(j["free"], c.free);
  EXPECT_EQ(j["occupied"], c.occupied);
  EXPECT_EQ(j["roi"], c.roi);
  EXPECT_EQ(j["roi_unknown"].get<int64_t>() + j["roi_free"].get<int64_t>() + j["roi_occupied"].get<int64_t>(), c.roi);
  EXPECT_DOUBLE_EQ(j["map_entropy_bits"].get<double>(), grid.map_entropy_bits());
  EXPECT_DOUBLE_EQ(j["roi_entropy_bits"].get<double>(), grid.roi_entropy_bits());
  EXPECT_EQ(j["grid"]["num_cells"], grid.num_cells());
  EXPECT_EQ(j["grid"]["resolution"], 0.3);
}

}  // namespace
}  // namespace coexplore
