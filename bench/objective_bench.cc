// Objective scoring speed: 21 viewpoints on the simulation's 30 x 30 x 10 m map
// at 0.3 m after one human scan, robot D455 at 5 m range, one thread
// (issue target <= 3 ms each); and the whole 2D example of figs. 3-4 (<= 1 s).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <memory>
#include <vector>

#include "coexplore/map/roi_frustum.h"
#include "coexplore/map/scan_integrator.h"
#include "coexplore/experiments/heatmap2d.h"
#include "coexplore/objective/objective.h"
#include "coexplore/sensor/depth_camera.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

// Distance along a unit ray to the floor z = 0 or a box wall, whichever is nearer.
double cast_scene(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  if (d.z() < 0) best = -o.z() / d.z();
  const Eigen::Vector3d lo(10.0, 12.0, 0.0), hi(10.6, 18.0, 4.0);
  double t0 = 0, t1 = best;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return best;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 ? std::min(best, t0) : best;
}

struct Scene3D {
  GridGeometry geom{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(30, 30, 10), 0.3};
  OccupancyGrid map{geom};
  std::vector<Eigen::Isometry3d> viewpoints;

  Scene3D() {
    // Human at (5, 15, 1.7) facing +x at a 6 m wide, 4 m tall wall 5 m ahead.
    const DepthCamera human = DepthCamera::D455(10.0, 4);
    const Eigen::Isometry3d pose = camera_pose_from_yaw({5.0, 15.0, 1.7}, 0.0);
    DepthImage img{human.intrinsics().width, human.intrinsics().height, {}};
    img.depth.resize(size_t(img.width) * img.height, 0.0f);
    for (int v = 0; v < img.height; ++v) {
      for (int u = 0; u < img.width; ++u) {
        const Eigen::Vector3d ray_c = human.back_project(u, v, 1.0);
        const Eigen::Vector3d dir = (pose.linear() * ray_c).normalized();
        const double t = cast_scene(pose.translation(), dir);
        if (std::isfinite(t)) img.depth[size_t(v) * img.width + u] = float(t / ray_c.norm());
      }
    }
    mark_roi(map, RoiFrustum(human, pose, 10.0, 0.4));
    ScanOptions opt;
    opt.max_range = 10.0;
    opt.distance_max = 5.0;
    ScanIntegrator integ(geom);
    integ.integrate(map, pose.translation(),
                    human.depth_to_points(img, pose, NoReturnPolicy::kMaxRange), opt);
    // 21 primitive end poses 1.5 m from a robot beside the human.
    const Eigen::Vector3d start(5.5, 14.0, 1.5);
    for (int iz = 0; iz < 3; ++iz) {
      for (int iy = 0; iy < 7; ++iy) {
        const double yaw = -0.45 + 0.15 * iy;
        const Eigen::Vector3d p = start + 1.5 * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0) +
                                  Eigen::Vector3d(0, 0, 0.3 * (iz - 1));
        viewpoints.push_back(camera_pose_from_yaw(p, yaw));
      }
    }
  }
};

const Scene3D& scene3d() {
  static const Scene3D s;
  return s;
}

void BM_ScoreViewpoints(benchmark::State& state, const char* name) {
  const Scene3D& s = scene3d();
  const auto obj = make_objective(name, ObjectiveParams{}, DepthCamera::D455(5.0, 2), s.geom);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  double sum = 0;
  for (auto _ : state) {
    const std::vector<double> v = score_viewpoints(*obj, s.map, s.viewpoints);
    sum = v[10];
    benchmark::DoNotOptimize(sum);
  }
  state.counters["viewpoints"] = double(s.viewpoints.size());
}
BENCHMARK_CAPTURE(BM_ScoreViewpoints, csqmi, "csqmi")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScoreViewpoints, roi_csqmi, "roi_csqmi")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScoreViewpoints, oavi, "oavi")->Unit(benchmark::kMillisecond);

// The whole 2D example; Arg = thread limit (0: oneTBB's default).
void BM_Heatmap2D(benchmark::State& state) {
  std::unique_ptr<tbb::global_control> limit;
  if (state.range(0) > 0) {
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  size_t(state.range(0)));
  }
  const Heatmap2DParams params;
  for (auto _ : state) {
    const Heatmap2D h = compute_heatmap2d(params);
    benchmark::DoNotOptimize(h.oavi.data());
  }
}
BENCHMARK(BM_Heatmap2D)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace coexplore
