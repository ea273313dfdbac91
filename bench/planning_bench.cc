// One full planning step in the simulation configuration (issue 4 target:
// <= 5 ms median each): generate the 21 paper_sim primitives from a moving
// state, check them against the map, score the feasible ones' end viewpoints.
// Map: 30 x 30 x 10 m at 0.3 m after one human scan (D455, 10 m, 4x) with its
// ROI and four robot scans (D455, 5 m, 2x) of a seeded synthetic room. One thread.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <memory>
#include <string>

#include "coexplore/map/roi_frustum.h"
#include "coexplore/map/scan_integrator.h"
#include "coexplore/map/test/synthetic_scene.h"
#include "coexplore/objective/objective.h"
#include "coexplore/planning/planner.h"
#include "coexplore/sensor/depth_camera.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

struct PlanScene {
  GridGeometry geom{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(30, 30, 10), 0.3};
  OccupancyGrid map{geom};
  RobotState state;

  PlanScene() {
    const Eigen::Vector3d human_pos(15.0, 15.0, 1.7);
    const testing::Scene scene = testing::random_scene(2, human_pos, 12);
    ScanIntegrator integrator(geom);
    const DepthCamera human = DepthCamera::D455(10.0, 4);
    const Eigen::Isometry3d human_pose = camera_pose_from_yaw(human_pos, 0.0);
    ScanOptions human_opt;
    human_opt.max_range = 10.0;
    human_opt.distance_max = 5.0;
    integrator.integrate(map, human_pos, testing::render_points(human, human_pose, scene, 1), human_opt);
    mark_roi(map, RoiFrustum(human, human_pose, 10.0, 0.4));
    // The robot starts beside the human and has flown a short arc, scanning.
    const DepthCamera robot = DepthCamera::D455(5.0, 2);
    ScanOptions robot_opt;
    robot_opt.max_range = 5.0;
    robot_opt.distance_max = 5.0;
    const PrimitiveLibrary lib(PrimitiveLibraryConfig::PaperSim());
    RobotState s = RobotState::At({14.5, 14.2, 1.8}, 0.3);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Isometry3d pose = camera_pose_from_yaw(s.position, s.yaw);
      integrator.integrate(map, s.position, testing::render_points(robot, pose, scene, 10 + k), robot_opt);
      s = lib.forward(s)[12].state_at(0.5);  // gentle left arc, half a period per scan
    }
    state = s;
  }
};

const PlanScene& plan_scene() {
  static const PlanScene scene;
  return scene;
}

void BM_PlanStep(benchmark::State& st, const std::string& name) {
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  const PlanScene& scene = plan_scene();
  const auto objective = make_objective(name, ObjectiveParams{}, DepthCamera::D455(5.0, 2), scene.geom);
  const Planner planner(scene.geom, PlannerConfig::PaperSim());
  PlanResult r;
  for (auto _ : st) {
    r = planner.plan(scene.map, scene.state, *objective);
    benchmark::DoNotOptimize(r.chosen);
  }
  st.counters["feasible"] = r.num_feasible_forward();
  st.counters["chosen"] = r.chosen;
  st.counters["outcome"] = static_cast<int>(r.outcome);
  int occ = 0, unk = 0;
  for (int i = 0; i < r.num_forward; ++i) {
    occ += r.candidates[i].collision.reason == CollisionReason::kOccupied;
    unk += r.candidates[i].collision.reason == CollisionReason::kUnknown;
  }
  st.counters["blocked_occ"] = occ;
  st.counters["blocked_unk"] = unk;
  st.counters["unknown_frac"] =
      double(scene.map.counts().unknown) / double(scene.map.num_cells());
}

BENCHMARK_CAPTURE(BM_PlanStep, csqmi, std::string("csqmi"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanStep, roi_csqmi, std::string("roi_csqmi"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanStep, oavi, std::string("oavi"))->Unit(benchmark::kMillisecond);

// The planner's own share: the same step with a free objective (check + select).
void BM_PlanStepCheckOnly(benchmark::State& st) {
  struct Zero : Objective {
    std::string_view name() const override { return "zero"; }
    double score(const OccupancyGrid&, const Eigen::Isometry3d&) const override { return 1.0; }
  } zero;
  const PlanScene& scene = plan_scene();
  const Planner planner(scene.geom, PlannerConfig::PaperSim());
  for (auto _ : st) benchmark::DoNotOptimize(planner.plan(scene.map, scene.state, zero).chosen);
}
BENCHMARK(BM_PlanStepCheckOnly)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace coexplore
