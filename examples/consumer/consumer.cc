// The engine loop outside coexplore's tree, against the installed library: the
// simulator renders the human's one view and the robot's frames in a built-in
// world; the engine maps them and chooses the robot's motions.
//
// Prints one line per plan (outcome, chosen candidate, score) and the map
// entropy; exits 1 on an exception, a step with no safe motion, a collision
// with the true geometry, or a map that learned nothing.

#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "coexplore/engine/explorer.h"
#include "coexplore/engine/explorer_config.h"
#include "coexplore/sensor/frames.h"
#include "coexplore/sim/ray_scene.h"
#include "coexplore/sim/simulated_camera.h"
#include "coexplore/sim/world.h"

namespace {

int run() {
  using namespace coexplore;
  constexpr int kSteps = 10;
  constexpr uint64_t kSeed = 1;

  const World world = make_builtin_world("two_walls");
  const RayScene scene(world.mesh);

  // The engine: the world's box at the world's resolution; everything else
  // (sensors, objective, planner) at the paper's simulation defaults.
  ExplorerConfig config;
  config.map.grid.min = world.box.min();
  config.map.grid.max = world.box.max();
  config.map.grid.resolution = world.resolution;
  Explorer explorer(config, "oavi");

  // The simulated cameras are the config's sensors. Their no-return pixels
  // become points just beyond max range, which only clear space.
  const SimulatedCamera human_camera(config.map.human.camera);
  const SimulatedCamera robot_camera(config.map.robot.camera);
  // t = 0: the human's one view marks the region of interest.
  const std::vector<Eigen::Vector3f> human_points = human_camera.capture(scene, world.human_pose, kSeed);
  const FrameReport human = explorer.add_human_view(0.0, world.human_pose, human_points, PointFrame::kWorld);
  const double entropy_start = explorer.map().map_entropy_bits();
  std::printf("world %s: %zu cells of %.2f m; human view: %lld points, %lld ROI cells; map entropy %.1f bits\n",
              world.name.c_str(), static_cast<size_t>(explorer.map().num_cells()), world.resolution,
              static_cast<long long>(human.points), static_cast<long long>(human.roi_marked), entropy_start);

  // The robot starts at rest, clear of the walls, facing where the human looks.
  const Eigen::Vector3d start = sample_robot_start(world, scene, 0.5, kSeed);
  RobotState state = RobotState::At(start, world.human_yaw());
  const double radius = config.planner.collision.robot_radius;
  const double dt = config.planner.mapping_period();
  const int frames_per_plan = static_cast<int>(std::lround(config.planner.planning_period() / dt));

  bool ok = true;
  std::vector<Eigen::Vector3f> frame;
  for (int step = 0; step < kSteps; ++step) {
    const double t = step * config.planner.planning_period();
    const Plan plan = explorer.plan(t, state);
    std::printf("plan %d at t = %4.1f s: %-14s chosen %2d (library %2d) score %10.4f  (%.1f ms)\n", step, t,
                to_string(plan.outcome()), plan.result.chosen, plan.library_index, plan.score(), plan.planning_ms());
    if (plan.outcome() == PlanOutcome::kNoSafeMotion) {
      std::fprintf(stderr, "consumer: plan %d found no safe motion\n", step);
      ok = false;
    }
    // Fly one planning period along the committed motion, mapping as we go.
    for (int k = 0; k < frames_per_plan; ++k) {
      const double tk = t + k * dt;
      const Eigen::Isometry3d pose = camera_pose_from_yaw(state.position, state.yaw);
      robot_camera.capture(scene, pose, kSeed + 1000 + static_cast<uint64_t>(step * frames_per_plan + k), frame);
      explorer.add_robot_frame(tk, pose, frame, PointFrame::kWorld);
      state = explorer.reference_state(tk + dt);
      if (scene.sphere_contact(state.position, radius)) {
        std::fprintf(stderr, "consumer: collision at t = %.1f s\n", tk + dt);
        ok = false;
      }
    }
  }

  const double entropy_end = explorer.map().map_entropy_bits();
  std::printf("robot at (%.2f, %.2f, %.2f) after %d plans; map entropy %.1f -> %.1f bits\n", state.position.x(),
              state.position.y(), state.position.z(), kSteps, entropy_start, entropy_end);
  if (!(std::isfinite(entropy_end) && entropy_end < entropy_start)) {
    std::fprintf(stderr, "consumer: the robot's frames did not lower the map entropy\n");
    ok = false;
  }
  return ok ? 0 : 1;
}

}  // namespace

int main() {
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 1;
  }
}
