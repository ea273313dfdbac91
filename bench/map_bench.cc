// One robot frame into our grid vs into an OctoMap, both exact (issue 15's
// targets: ours at least 12x faster without eq. 1 and 6x with it). D455
// downsampled 2x (424 x 240 rays), a room scene at 1 to 5 m, 5 m range, 0.3 m
// cells, a 30 x 30 x 10 m grid.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>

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

// Why the 5x target cannot be met exactly: the rays OctoMap's discretised
// insert saves are the ones that decide the grazed cells. Endpoints snapped to
// the centres of sub-cells of res / Arg and deduplicated (what discretize does
// with Arg = 1), then integrated exactly: counters give the rays cast and the
// touched cells whose state (unknown / free / occupied) differs from the exact
// integration of every point, against the 0.1% the agreement test allows.
// The time includes snapping and deduplication (a sort).
void BM_IntegrateSnappedScan(benchmark::State& state) {
  const Frame& f = frame();
  ScanOptions opt;
  opt.max_range = 5.0;
  opt.update_distance = false;
  OccupancyGrid exact(f.geometry);
  ScanIntegrator(f.geometry).integrate(exact, f.origin, f.points, opt);
  const double s = f.geometry.resolution() / double(state.range(0));
  const Eigen::Vector3d lo = f.geometry.min();
  std::vector<std::pair<uint64_t, Eigen::Vector3f>> keyed;
  std::vector<Eigen::Vector3f> snapped;
  OccupancyGrid grid(f.geometry);
  ScanIntegrator integ(f.geometry);
  for (auto _ : state) {
    keyed.clear();
    for (const auto& p : f.points) {
      const Eigen::Vector3d q = ((p.cast<double>() - lo) / s).array().floor();
      const uint64_t key = (uint64_t(q.x()) << 42) | (uint64_t(q.y()) << 21) | uint64_t(q.z());
      keyed.emplace_back(key, (lo + (q.array() + 0.5).matrix() * s).cast<float>());
    }
    std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    snapped.clear();
    for (size_t i = 0; i < keyed.size(); ++i) {
      if (i == 0 || keyed[i].first != keyed[i - 1].first) snapped.push_back(keyed[i].second);
    }
    state.PauseTiming();
    grid = OccupancyGrid(f.geometry);  // a fresh map per iteration, so the counters compare one scan
    state.ResumeTiming();
    integ.integrate(grid, f.origin, snapped, opt);
  }
  int64_t touched = 0, differ = 0;
  auto state_of = [](float l) { return l == 0.0f ? 0 : l > 0.0f ? 2 : 1; };
  for (int64_t i = 0; i < f.geometry.num_cells(); ++i) {
    const int a = state_of(exact.log_odds(i)), b = state_of(grid.log_odds(i));
    if (a == 0 && b == 0) continue;
    ++touched;
    differ += a != b;
  }
  state.counters["rays"] = double(snapped.size());
  state.counters["touched"] = double(touched);
  state.counters["differ_pct"] = 100.0 * double(differ) / double(touched);
}

// A revisit: the 10th of 10 frames from nearby poses (8 cm and 3 degrees
// apart) in the room the first 9 have mapped, into our grid and into an
// OctoMap (exact insert) holding the same 9 frames. Each iteration starts
// from a copy of the mapped state (not timed).
struct Revisit {
  static constexpr int kFrames = 10;
  GridGeometry geometry{{-15.0, -15.0, -5.0}, {15.0, 15.0, 5.0}, 0.3};
  std::vector<Eigen::Vector3d> origins;
  std::vector<std::vector<Eigen::Vector3f>> points;
  std::vector<octomap::Pointcloud> clouds;
  Revisit() {
    const DepthCamera cam = DepthCamera::D455(5.0, 2);
    const testing::Scene scene = testing::random_scene(42, {0, 0, 0}, 15);
    for (int k = 0; k < kFrames; ++k) {
      const Eigen::Vector3d o(0.15 + 0.08 * k, -0.05 + 0.03 * k, 0.2);
      origins.push_back(o);
      points.push_back(testing::render_points(cam, camera_pose_from_yaw(o, 0.4 + 0.05 * k), scene, 43 + k, 0.02));
      octomap::Pointcloud c;
      for (const auto& p : points.back()) c.push_back(p.x(), p.y(), p.z());
      clouds.push_back(std::move(c));
    }
  }
  octomap::point3d octomap_origin(int k) const {
    return octomap::point3d(float(origins[k].x()), float(origins[k].y()), float(origins[k].z()));
  }
};

const Revisit& revisit() {
  static const Revisit r;
  return r;
}

void integrate_revisit(benchmark::State& state, bool distance) {
  const Revisit& r = revisit();
  ScanOptions opt;
  opt.max_range = 5.0;
  opt.distance_max = 5.0;
  opt.update_distance = distance;
  OccupancyGrid mapped(r.geometry);
  ScanIntegrator integ(r.geometry);
  for (int k = 0; k + 1 < Revisit::kFrames; ++k) integ.integrate(mapped, r.origins[k], r.points[k], opt);
  OccupancyGrid grid(mapped);
  ScanReport rep;
  for (auto _ : state) {
    state.PauseTiming();
    grid = mapped;
    state.ResumeTiming();
    rep = integ.integrate(grid, r.origins.back(), r.points.back(), opt);
    benchmark::DoNotOptimize(grid.log_odds_data());
  }
  state.counters["rays"] = double(r.points.back().size());
  state.counters["cells_missed"] = double(rep.cells_missed);
  state.counters["cells_hit"] = double(rep.cells_hit);
}

void BM_IntegrateRevisit(benchmark::State& state) { integrate_revisit(state, true); }
void BM_IntegrateRevisitNoDistance(benchmark::State& state) { integrate_revisit(state, false); }

void BM_OctomapInsertRevisitExact(benchmark::State& state) {
  const Revisit& r = revisit();
  octomap::OcTree mapped(r.geometry.resolution());
  for (int k = 0; k + 1 < Revisit::kFrames; ++k) {
    mapped.insertPointCloud(r.clouds[k], r.octomap_origin(k), 5.0, /*lazy_eval=*/false, /*discretize=*/false);
  }
  for (auto _ : state) {
    state.PauseTiming();
    auto tree = std::make_unique<octomap::OcTree>(mapped);
    state.ResumeTiming();
    tree->insertPointCloud(r.clouds.back(), r.octomap_origin(Revisit::kFrames - 1), 5.0, false, false);
    benchmark::DoNotOptimize(tree->size());
    state.PauseTiming();  // the copy's destruction is not timed either
    tree.reset();
    state.ResumeTiming();
  }
  state.counters["rays"] = double(r.points.back().size());
}

BENCHMARK(BM_IntegrateScan)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IntegrateScanNoDistance)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctomapInsertScan)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctomapInsertScanExact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IntegrateSnappedScan)->Arg(1)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IntegrateRevisit)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IntegrateRevisitNoDistance)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctomapInsertRevisitExact)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace coexplore
