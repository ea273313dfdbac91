// Our integration against OctoMap's insertPointCloud (discretize off) on the
// same scans, resolution, sensor model and max range, with aligned grids.
#include <gtest/gtest.h>

#include <octomap/octomap.h>

#include "coexplore/map/scan_integrator.h"
#include "coexplore/map/test/synthetic_scene.h"

namespace coexplore {
namespace {

struct Agreement {
  int64_t touched = 0;  // cells observed by either map
  int64_t agree = 0;    // same state (free / occupied / unknown) in both
  int64_t ours_only = 0, octomap_only = 0, flipped = 0;
  int64_t occupied = 0, free = 0;
  int64_t same_log_odds = 0;  // agreeing cells whose log-odds also match (1e-4)
};

Agreement compare(const OccupancyGrid& grid, octomap::OcTree& tree) {
  const GridGeometry& g = grid.geometry();
  const double res = g.resolution();
  tree.expand();  // every leaf at full depth, one per cell
  // Our cell (ix, iy, iz) is OctoMap key floor(min / res) + ix + 32768: min is a multiple of res.
  Eigen::Vector3i offset;
  for (int a = 0; a < 3; ++a) offset[a] = static_cast<int>(std::lround(g.min()[a] / res)) + 32768;
  Agreement r;
  std::vector<uint8_t> seen(g.num_cells(), 0);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getKey();
    const CellIndex c(int(k[0]) - offset.x(), int(k[1]) - offset.y(), int(k[2]) - offset.z());
    const bool occ = tree.isNodeOccupied(*it);
    ++r.touched;
    if (!g.contains(c)) {
      ++r.octomap_only;
      continue;
    }
    const int64_t i = g.linear(c);
    seen[i] = 1;
    const CellState s = grid.state(i);
    if (s == CellState::kUnknown) {
      ++r.octomap_only;
    } else if ((s == CellState::kOccupied) == occ) {
      ++r.agree;
      ++(occ ? r.occupied : r.free);
      r.same_log_odds += std::fabs(grid.log_odds(i) - it->getLogOdds()) < 1e-4f;
    } else {
      ++r.flipped;
    }
  }
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    if (grid.observed(i) && !seen[i]) {
      ++r.touched;
      ++r.ours_only;
    }
  }
  return r;
}

TEST(OctomapAgreement, FreeAndOccupiedAgreeOnRandomScenes) {
  const double res = 0.2;
  const double max_range = 5.0;
  // min a multiple of res; big enough to hold every cell within max range.
  const GridGeometry g({-8.0, -8.0, -6.0}, {8.0, 8.0, 6.0}, res);
  OccupancyGrid grid(g);
  ScanIntegrator integ(g);
  ScanOptions opt;
  opt.max_range = max_range;
  opt.update_distance = true;  // does not affect occupancy
  octomap::OcTree tree(res);
  tree.setProbHit(opt.model.p_hit);
  tree.setProbMiss(opt.model.p_miss);
  tree.setClampingThresMin(opt.model.p_min);
  tree.setClampingThresMax(opt.model.p_max);
  tree.setOccupancyThres(0.5);

  const DepthCamera cam = DepthCamera::D455(max_range, 4);  // 212 x 120 rays
  int64_t no_return = 0;
  for (uint64_t s = 0; s < 5; ++s) {
    const testing::Scene scene = testing::random_scene(7 + s, {0, 0, 0}, 15);
    const Eigen::Vector3d pos(0.37 * s - 0.5, 0.23 * s - 0.3, 0.11 * s + 0.013);
    const Eigen::Isometry3d pose = camera_pose_from_yaw(pos, 1.3 * s + 0.2);
    const auto pts = testing::render_points(cam, pose, scene, 50 + s, 0.03);
    // The origin as OctoMap will see it (float), so that both cast the same rays.
    const Eigen::Vector3d origin = pos.cast<float>().cast<double>();
    const ScanReport rep = integ.integrate(grid, origin, pts, opt);
    no_return += rep.no_return;
    octomap::Pointcloud cloud;
    for (const auto& p : pts) cloud.push_back(p.x(), p.y(), p.z());
    tree.insertPointCloud(cloud, octomap::point3d(float(origin.x()), float(origin.y()), float(origin.z())),
                          max_range, /*lazy_eval=*/false, /*discretize=*/false);
  }
  EXPECT_GT(no_return, 1000);  // dropout and open views exercise the no-return path
  const Agreement a = compare(grid, tree);
  // Differences come from OctoMap's own float arithmetic only: it casts in
  // single precision, rounds the cell border offset res/2 to float
  // ((float)(step * res * 0.5) in computeRayKeys) and normalises the ray before
  // walking, so a ray that passes within ~1e-7 m of a cell edge or corner can
  // step into a neighbour one of us skips, and a point within ~1e-7 of a face
  // can fall on the other side. Those rays flip or add single cells; OctoMap's
  // range test is also done in float. Everything else is identical by design
  // (on these seeds the agreement is in fact 100%).
  const double frac = double(a.agree) / double(a.touched);
  EXPECT_GE(frac, 0.999) << "touched " << a.touched << " agree " << a.agree << " ours_only " << a.ours_only
                         << " octomap_only " << a.octomap_only << " flipped " << a.flipped;
  // Not only the classification: the log-odds themselves (same hit/miss counts per cell).
  EXPECT_GE(double(a.same_log_odds) / double(a.agree), 0.999);
  EXPECT_GT(a.occupied, 3000);
  EXPECT_GT(a.free, 20000);
  RecordProperty("agreement", std::to_string(frac));
  std::printf("agreement %.6f over %ld cells (free %ld occupied %ld; ours-only %ld, octomap-only %ld, flipped %ld)\n",
              frac, long(a.touched), long(a.free), long(a.occupied), long(a.ours_only), long(a.octomap_only),
              long(a.flipped));
}

}  // namespace
}  // namespace coexplore
