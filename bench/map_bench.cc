// One robot frame into our grid vs into an OctoMap (issue 2's target: ours at
// least 5x faster). D455 downsampled 2x (424 x 240 rays), a room scene at 1 to
// 5 m, 5 m range, 0.3 m cells, a 30 x 30 x 10 m grid.
#include <benchmark/benchmark.h>

#include <octomap/octomap.h>

#include "coexplore/map/scan_integrator.h"
#include "coexplore/map/test/synthetic_scene.h"

namespace coexplore {
namespace {

struct Frame {
  GridGeometry geometry{{-15.0, -15.0, -5.0}, {15.0, 15.0, 5.0}, 0.3};
  Eigen::Vector3d origin{0.15, -0.05, 0.2};
  std::vector<Eigen::Vector3f> points;
  octomap::Pointcloud cloud;
  Frame() {
    const DepthCamera cam = DepthCamera::D455(5.0, 2);
    const testing::Scene scene = testing::random_scene(42, {0, 0, 0}, 15);
    points = testing::render_points(cam, camera_pose_from_yaw(origin, 0.4), scene, 43, 0.02);
    for (const auto& p : points) cloud.push_back(p.x(), p.y(), p.z());
  }
};

const Frame& frame() {
  static const Frame f;
  return f;
}

// A fresh map each iteration would time the allocation; instead the same frame
// is integrated again and again into one grid (log-odds saturate at the clamp
// bounds, which costs the same per cell).
void integrate(benchmark::State& state, bool distance) {
  const Frame& f = frame();
  OccupancyGrid grid(f.geometry);
  ScanIntegrator integ(f.geometry);
  ScanOptions opt;
  opt.max_range = 5.0;
  opt.distance_max = 5.0;
  opt.update_distance = distance;
  ScanReport r;
  for (auto _ : state) {
    r = integ.integrate(grid, f.origin, f.points, opt);
    benchmark::DoNotOptimize(grid.log_odds_data());
  }
  state.counters["rays"] = double(f.points.size());
  state.counters["cells_missed"] = double(r.cells_missed);
  state.counters["cells_hit"] = double(r.cells_hit);
  state.SetItemsProcessed(state.iterations() * int64_t(f.points.size()));
}

void BM_IntegrateScan(benchmark::State& state) { integrate(state, true); }
void BM_IntegrateScanNoDistance(benchmark::State& state) { integrate(state, false); }

void octomap_insert(benchmark::State& state, bool discretize) {
  const Frame& f = frame();
  octomap::OcTree tree(f.geometry.resolution());
  const octomap::point3d o(float(f.origin.x()), float(f.origin.y()), float(f.origin.z()));
  for (auto _ : state) {
    tree.insertPointCloud(f.cloud, o, 5.0, /*lazy_eval=*/false, discretize);
    benchmark::DoNotOptimize(tree.size());
  }
  state.counters["rays"] = double(f.points.size());
  state.counters["leafs"] = double(tree.getNumLeafNodes());
  state.SetItemsProcessed(state.iterations() * int64_t(f.points.size()));
}

// The comparison: OctoMap in its fastest mode (endpoints discretised to cells).
void BM_OctomapInsertScan(benchmark::State& state) { octomap_insert(state, true); }
// The mode the agreement test compares against (same rays as ours).
void BM_OctomapInsertScanExact(benchmark::State& state) { octomap_insert(state, false); }

BENCHMARK(BM_IntegrateScan)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IntegrateScanNoDistance)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctomapInsertScan)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctomapInsertScanExact)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace coexplore
