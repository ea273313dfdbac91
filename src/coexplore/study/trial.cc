#include "coexplore/study/trial.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <map>
#include <stdexcept>

#include "coexplore/io/atomic_file.h"
#include "coexplore/io/map_writers.h"
#include "coexplore/io/point_cloud.h"
#include "coexplore/map/roi_frustum.h"
#include "coexplore/map/scan_integrator.h"
#include "coexplore/objective/objective.h"
#include "coexplore/sensor/frames.h"
#include "coexplore/sim/ray_scene.h"

namespace coexplore {

TrialConfig::TrialConfig() : robot(default_robot_sensor()), human(default_human_sensor()) {
  // A simulated depth camera reads 0 where nothing is within range: free space.
  robot.no_return = NoReturnPolicy::kMaxRange;
  human.no_return = NoReturnPolicy::kMaxRange;
  robot_sim.no_return = NoReturnPolicy::kMaxRange;
  human_sim.no_return = NoReturnPolicy::kMaxRange;
}

TrialConfig TrialConfig::PaperHw() {
  TrialConfig c;
  c.resolution = 0.2;
  c.duration_s = 120.0;
  c.robot.camera = DepthCamera::D455(2.0, 2);
  c.human.camera = DepthCamera::D455(6.0, 4);
  c.human.fov_fraction = 0.3;
  c.objective.max_range = 2.0;
  c.planner = PlannerConfig::PaperHw();
  c.start_clearance = 0.02;  // the arena is 2 m tall: 0.35 m from the start height to the ceiling
  return c;
}

void TrialConfig::validate() const {
  if (!(resolution >= 0.0 && std::isfinite(resolution))) {
    throw std::invalid_argument(fmt::format("trial resolution must be >= 0, got {}", resolution));
  }
  if (!(duration_s > 0.0 && std::isfinite(duration_s))) {
    throw std::invalid_argument(fmt::format("trial duration must be positive, got {}", duration_s));
  }
  if (!(start_clearance >= 0.0)) {
    throw std::invalid_argument(fmt::format("start_clearance must be >= 0, got {}", start_clearance));
  }
  robot.model.validate();
  human.model.validate();
  robot_sim.validate();
  human_sim.validate();
  objective.validate();
  planner.validate();
  const double ratio = planner.mapping_rate_hz / planner.planning_rate_hz;
  if (std::fabs(ratio - std::round(ratio)) > 1e-9 || std::fabs(planner.mapping_rate_hz - std::round(planner.mapping_rate_hz)) > 1e-9) {
    throw std::invalid_argument(fmt::format(
        "mapping rate ({} Hz) must be a whole number of Hz and a multiple of the planning rate ({} Hz)",
        planner.mapping_rate_hz, planner.planning_rate_hz));
  }
}

namespace {

// Seeds derived from the trial seed: one stream for the start, one per frame.
uint64_t mix(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

TrialOutcome run_trial(const World& world, const std::string& objective_name, uint64_t seed,
                       const TrialConfig& config) {
  config.validate();
  world.validate();
  const auto wall_start = std::chrono::steady_clock::now();
  const double res = config.resolution > 0 ? config.resolution : world.resolution;
  const GridGeometry geom(world.box.min(), world.box.max(), res);
  RayScene scene(world.mesh);
  TrialOutcome out;
  out.map = std::make_unique<OccupancyGrid>(geom);
  OccupancyGrid& map = *out.map;
  ScanIntegrator integrator(geom);
  const double d_max = config.robot.camera.max_range();
  const auto objective = make_objective(objective_name, config.objective, config.robot.camera, geom);
  // Eq. 1 only for an objective that reads the distance (or when asked).
  const bool distance = config.always_update_distance || objective->reads_distance();
  ScanOptions human_scan = config.human.scan_options(d_max);
  human_scan.update_distance = human_scan.update_distance && distance;

  // t = 0: the human's one scan marks the ROI and is fused.
  const RoiFrustum roi(config.human.camera, world.human_pose, config.human.camera.max_range(),
                       config.human.fov_fraction, geom.is_planar());
  mark_roi(map, roi);
  SimulatedCamera human_cam(config.human.camera, config.human_sim);
  const auto human_points = human_cam.capture(scene, world.human_pose, mix(seed, 2));
  integrator.integrate(map, world.human_position(), human_points, human_scan);
  // The ROI cells the human could not see: their first observation times tell
  // which part of the occluded region the robot explores first.
  std::vector<int64_t> occluded;
  for (int64_t i = 0; i < map.num_cells(); ++i)
    if (map.roi(i) && !map.observed(i)) occluded.push_back(i);
  std::vector<char> occluded_seen(occluded.size(), 0);
  constexpr int64_t kFirstOccluded = 100;
  double early_sum = 0;
  int64_t early_n = 0;

  const Planner planner(geom, config.planner);
  const SimulatedCamera robot_cam(config.robot.camera, config.robot_sim);
  ScanOptions robot_scan = config.robot.scan_options(d_max);
  robot_scan.update_distance = robot_scan.update_distance && distance;
  const double radius = config.planner.collision.robot_radius;

  // A seeded start in the 4 x 4 m box, clear of the true geometry and seen by
  // the human (so it is known free space, never inside an obstacle).
  const Eigen::Vector3d start = sample_robot_start(world, scene, radius + config.start_clearance, mix(seed, 1));
  if (map.state(geom.linear(geom.cell_of(start))) == CellState::kOccupied) {
    throw std::runtime_error(fmt::format("world '{}': the drawn start lies in an occupied cell", world.name));
  }
  RobotState state = RobotState::At(start, world.human_yaw());
  const int rate = static_cast<int>(std::lround(config.planner.mapping_rate_hz));
  const int plan_every = static_cast<int>(std::lround(config.planner.mapping_rate_hz / config.planner.planning_rate_hz));
  const int64_t steps = std::llround(config.duration_s * rate);
  const double dt = 1.0 / rate;

  TrialSummary& s = out.summary;
  s.env = world.name;
  s.objective = objective_name;
  s.seed = seed;
  s.duration_s = config.duration_s;
  s.roi_entropy_initial = map.roi_entropy_bits();
  s.map_entropy_initial = map.map_entropy_bits();
  std::vector<double> plan_ms;
  std::map<std::string, int64_t> outcomes, blocked;  // diagnostics: plan outcomes, forward feasibility
  std::unique_ptr<MotionPrimitive> primitive;
  double primitive_t0 = 0;
  int64_t seconds_since_entry = -1, seconds_in_roi = 0;
  std::vector<Eigen::Vector3f> frame;

  for (int64_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / rate;
    double this_plan_ms = 0;
    if (k % plan_every == 0 && k < steps) {
      const PlanResult plan = planner.plan(map, state, *objective);
      primitive = std::make_unique<MotionPrimitive>(plan.chosen_primitive());
      primitive_t0 = t;
      this_plan_ms = plan.planning_ms;
      plan_ms.push_back(plan.planning_ms);
      if (plan.outcome != PlanOutcome::kBest) ++s.fallbacks;
      ++outcomes[to_string(plan.outcome)];
      for (int c = 0; c < plan.num_forward; ++c) ++blocked[to_string(plan.candidates[c].collision.reason)];
    }
    if (k % rate == 0) {  // a whole simulated second: one row
      out.series.push_back({t, map.roi_entropy_bits(), map.map_entropy_bits(), state.position.x(),
                            state.position.y(), state.position.z(), state.yaw, this_plan_ms});
      const bool inside = roi.contains(state.position);
      if (inside && seconds_since_entry < 0) seconds_since_entry = 0;
      if (seconds_since_entry >= 0 && k > 0) {
        ++seconds_since_entry;
        seconds_in_roi += inside;
      }
      if (s.roi_half_time_s < 0 && map.roi_entropy_bits() <= 0.5 * s.roi_entropy_initial) s.roi_half_time_s = t;
      // The first kFirstOccluded occluded ROI cells observed (in index order
      // within a second): which part of the hidden region is explored first.
      for (size_t j = 0; j < occluded.size() && early_n < kFirstOccluded; ++j) {
        if (!occluded_seen[j] && map.observed(occluded[j])) {
          occluded_seen[j] = 1;
          early_sum += (geom.center(occluded[j]) - world.human_position()).norm();
          ++early_n;
        }
      }
    }
    out.trajectory.push_back(state.position.cast<float>());
    if (k == steps) break;
    // The frame taken at t, then fly on for one mapping period.
    const Eigen::Isometry3d pose = camera_pose_from_yaw(state.position, state.yaw);
    robot_cam.capture(scene, pose, mix(seed, 1000 + static_cast<uint64_t>(k)), frame);
    integrator.integrate(map, pose.translation(), frame, robot_scan);
    const RobotState next = primitive->state_at(t + dt - primitive_t0);
    s.distance_m += (next.position - state.position).norm();
    state = next;
    // Every mapping step is 0.1 s (<= 7.5 cm at 0.75 m/s, under half a cell).
    if (scene.sphere_contact(state.position, radius)) {
      if (s.collisions++ == 0)
        spdlog::warn("trial {}/{}/seed {}: first collision at t = {:.1f} s, ({:.2f}, {:.2f}, {:.2f})", world.name,
                     objective_name, seed, t + dt, state.position.x(), state.position.y(), state.position.z());
    }
  }
  s.roi_entropy_final = map.roi_entropy_bits();
  s.map_entropy_final = map.map_entropy_bits();
  double sum = 0, sq = 0;
  for (double v : plan_ms) sum += v;
  s.plan_ms_mean = plan_ms.empty() ? 0 : sum / plan_ms.size();
  for (double v : plan_ms) sq += (v - s.plan_ms_mean) * (v - s.plan_ms_mean);
  s.plan_ms_std = plan_ms.size() > 1 ? std::sqrt(sq / (plan_ms.size() - 1)) : 0;
  s.time_in_roi_fraction = seconds_since_entry > 0 ? double(seconds_in_roi) / seconds_since_entry : 0;
  s.early_occluded_distance_m = early_n > 0 ? early_sum / early_n : -1;
  s.extra["occluded_roi_cells"] = occluded.size();
  s.extra["robot_rays_per_frame"] = robot_cam.ray_count();
  s.extra["resolution"] = res;
  s.extra["plan_outcomes"] = outcomes;
  s.extra["forward_primitive_checks"] = blocked;
  // For the top-down figure: the human's FoV polygon and the occupied columns
  // at the end (unique xy of occupied cells between 0.5 m and 3 m up).
  nlohmann::json fov = nlohmann::json::array();
  for (int i : {0, 1, 2, 0}) fov.push_back({roi.vertices()[i].x(), roi.vertices()[i].y()});
  fov[1] = {0.5 * (roi.vertices()[1].x() + roi.vertices()[4].x()), 0.5 * (roi.vertices()[1].y() + roi.vertices()[4].y())};
  fov[2] = {0.5 * (roi.vertices()[2].x() + roi.vertices()[3].x()), 0.5 * (roi.vertices()[2].y() + roi.vertices()[3].y())};
  s.extra["human_fov_xy"] = fov;
  std::vector<char> column(static_cast<size_t>(geom.dims().x()) * geom.dims().y(), 0);
  nlohmann::json occ = nlohmann::json::array();
  for (int64_t i = 0; i < map.num_cells(); ++i) {
    if (map.state(i) != CellState::kOccupied) continue;
    const CellIndex c = geom.cell(i);
    const double z = geom.center(c).z() - world.box.min().z();
    char& seen = column[static_cast<size_t>(c.y()) * geom.dims().x() + c.x()];
    if (z < 0.5 || z > 3.0 || seen) continue;
    seen = 1;
    occ.push_back({geom.center(c).x(), geom.center(c).y()});
  }
  s.extra["occupied_xy"] = occ;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

void write_trial_outputs(const TrialOutcome& outcome, const std::filesystem::path& dir) {
  std::vector<Eigen::Vector3f> occupied;
  const OccupancyGrid& map = *outcome.map;
  for (int64_t i = 0; i < map.num_cells(); ++i)
    if (map.state(i) == CellState::kOccupied) occupied.push_back(map.geometry().center(i).cast<float>());
  AtomicFileSet files;
  files.stage(dir / "timeseries.csv", [&](std::ostream& o) { o << timeseries_csv(outcome.series); });
  files.stage(dir / "map.bt", [&](std::ostream& o) { write_octomap_bt(o, map); });
  files.stage(dir / "map.ply", [&](std::ostream& o) { write_ply(o, occupied, PlyFormat::kBinaryLittleEndian); });
  files.stage(dir / "trajectory.ply",
              [&](std::ostream& o) { write_ply(o, outcome.trajectory, PlyFormat::kBinaryLittleEndian); });
  files.commit();
}

}  // namespace coexplore
