#include "coexplore/experiments/trial.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <map>
#include <optional>
#include <stdexcept>

#include "coexplore/base/atomic_file.h"
#include "coexplore/io/map_writers.h"
#include "coexplore/io/point_cloud.h"
#include "coexplore/engine/explorer.h"
#include "coexplore/experiments/trial_metrics.h"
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

ExplorerConfig TrialConfig::explorer_config(const World& world) const {
  ExplorerConfig e;
  const double res = resolution > 0 ? resolution : world.resolution;
  e.map.grid.min = world.box.min();
  e.map.grid.max = world.box.max();
  e.map.grid.resolution = res;
  e.map.robot = robot;
  e.map.human = human;
  e.objective = objective;
  e.planner = planner;
  e.always_update_distance = always_update_distance;
  return e;
}

namespace {

// One trial in simulated time: the simulator renders the frames, the engine
// maps and plans, the trial flies the committed motion and keeps the metrics.
class TrialRun {
 public:
  TrialRun(const World& world, const std::string& objective, uint64_t seed, const TrialConfig& config)
      : world_(world),
        objective_(objective),
        seed_(seed),
        config_(config),
        scene_(world.mesh),
        explorer_(config.explorer_config(world), objective),
        human_cam_(config.human.camera, config.human_sim),
        robot_cam_(config.robot.camera, config.robot_sim),
        rate_(static_cast<int>(std::lround(config.planner.mapping_rate_hz))),
        plan_every_(static_cast<int>(std::lround(config.planner.mapping_rate_hz / config.planner.planning_rate_hz))) {}

  TrialOutcome run();

 private:
  void human_view();
  void place_robot();
  void replan(double t);
  void record_second(int64_t k, double t);
  void robot_frame(int64_t k, double t);
  void fly(double t);
  void summarise();

  const World& world_;
  const std::string& objective_;
  const uint64_t seed_;
  const TrialConfig& config_;
  RayScene scene_;
  Explorer explorer_;
  const SimulatedCamera human_cam_, robot_cam_;
  const int rate_, plan_every_;
  TrialOutcome out_;
  RobotState state_;
  std::optional<EarlyOccludedDistance> early_;
  std::optional<RoiHalfTime> half_time_;
  RoiDwell dwell_;
  double this_plan_ms_ = 0;
  std::vector<double> plan_ms_;
  std::map<std::string, int64_t> outcomes_, blocked_;  // diagnostics: plan outcomes, forward feasibility
  std::vector<Eigen::Vector3f> frame_;
};

// t = 0: the human's one view marks the ROI and is fused.
void TrialRun::human_view() {
  const auto points = human_cam_.capture(scene_, world_.human_pose, mix(seed_, 2));
  explorer_.add_human_view(0.0, world_.human_pose, points, PointFrame::kWorld);
  early_.emplace(explorer_.map(), world_.human_position());
}

// A seeded start in the 4 x 4 m box, clear of the true geometry and seen by
// the human (so it is known free space, never inside an obstacle).
void TrialRun::place_robot() {
  const Eigen::Vector3d start = trial_start_position(world_, scene_, seed_, config_);
  const OccupancyGrid& map = explorer_.map();
  if (map.state(map.geometry().linear(map.geometry().cell_of(start))) == CellState::kOccupied) {
    throw std::runtime_error(fmt::format("world '{}': the drawn start lies in an occupied cell", world_.name));
  }
  state_ = RobotState::At(start, world_.human_yaw());
}

void TrialRun::replan(double t) {
  const Plan plan = explorer_.plan(t, state_);
  this_plan_ms_ = plan.planning_ms();
  plan_ms_.push_back(plan.planning_ms());
  if (plan.outcome() != PlanOutcome::kBest) ++out_.summary.fallbacks;
  ++outcomes_[to_string(plan.outcome())];
  for (int c = 0; c < plan.result.num_forward; ++c) ++blocked_[to_string(plan.result.candidates[c].collision.reason)];
}

// A whole simulated second: one row of the time series and the metrics.
void TrialRun::record_second(int64_t k, double t) {
  const OccupancyGrid& map = explorer_.map();
  out_.series.push_back({t, map.roi_entropy_bits(), map.map_entropy_bits(), state_.position.x(), state_.position.y(),
                         state_.position.z(), state_.yaw, this_plan_ms_});
  dwell_.add_second(explorer_.roi_contains(state_.position), k == 0);
  half_time_->add_second(t, map.roi_entropy_bits());
  early_->add_second(map);
}

// The robot's frame taken at t.
void TrialRun::robot_frame(int64_t k, double t) {
  const Eigen::Isometry3d pose = camera_pose_from_yaw(state_.position, state_.yaw);
  robot_cam_.capture(scene_, pose, mix(seed_, 1000 + static_cast<uint64_t>(k)), frame_);
  explorer_.add_robot_frame(t, pose, frame_, PointFrame::kWorld);
}

// Fly on for one mapping period. Every period is 0.1 s (<= 7.5 cm at
// 0.75 m/s, under half a cell), so a contact cannot be stepped over.
void TrialRun::fly(double t) {
  const double dt = 1.0 / rate_;
  const RobotState next = explorer_.reference_state(t + dt);
  out_.summary.distance_m += (next.position - state_.position).norm();
  state_ = next;
  if (scene_.sphere_contact(state_.position, config_.planner.collision.robot_radius)) {
    if (out_.summary.collisions++ == 0)
      spdlog::warn("trial {}/{}/seed {}: first collision at t = {:.1f} s, ({:.2f}, {:.2f}, {:.2f})", world_.name,
                   objective_, seed_, t + dt, state_.position.x(), state_.position.y(), state_.position.z());
  }
}

TrialOutcome TrialRun::run() {
  const auto wall_start = std::chrono::steady_clock::now();
  human_view();
  place_robot();
  TrialSummary& s = out_.summary;
  s.env = world_.name;
  s.objective = objective_;
  s.seed = seed_;
  s.duration_s = config_.duration_s;
  s.roi_entropy_initial = explorer_.map().roi_entropy_bits();
  s.map_entropy_initial = explorer_.map().map_entropy_bits();
  half_time_.emplace(s.roi_entropy_initial);
  const int64_t steps = std::llround(config_.duration_s * rate_);
  for (int64_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / rate_;
    this_plan_ms_ = 0;
    if (k % plan_every_ == 0 && k < steps) replan(t);
    if (k % rate_ == 0) record_second(k, t);
    out_.trajectory.push_back(state_.position.cast<float>());
    if (k == steps) break;
    robot_frame(k, t);
    fly(t);
  }
  summarise();
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  out_.map = std::make_unique<OccupancyGrid>(explorer_.map());
  return std::move(out_);
}

void TrialRun::summarise() {
  const OccupancyGrid& map = explorer_.map();
  const GridGeometry& geom = map.geometry();
  TrialSummary& s = out_.summary;
  s.roi_entropy_final = map.roi_entropy_bits();
  s.map_entropy_final = map.map_entropy_bits();
  double sum = 0, sq = 0;
  for (double v : plan_ms_) sum += v;
  s.plan_ms_mean = plan_ms_.empty() ? 0 : sum / plan_ms_.size();
  for (double v : plan_ms_) sq += (v - s.plan_ms_mean) * (v - s.plan_ms_mean);
  s.plan_ms_std = plan_ms_.size() > 1 ? std::sqrt(sq / (plan_ms_.size() - 1)) : 0;
  s.time_in_roi_fraction = dwell_.fraction();
  s.roi_half_time_s = half_time_->seconds();
  s.early_occluded_distance_m = early_->metres();
  s.extra["occluded_roi_cells"] = early_->occluded_cells();
  s.extra["robot_rays_per_frame"] = robot_cam_.ray_count();
  s.extra["resolution"] = geom.resolution();
  s.extra["plan_outcomes"] = outcomes_;
  s.extra["forward_primitive_checks"] = blocked_;
  // For the top-down figure: the human's FoV polygon and the occupied columns
  // at the end (unique xy of occupied cells between 0.5 m and 3 m up).
  const RoiFrustum& roi = explorer_.roi_views().front();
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
    const double z = geom.center(c).z() - world_.box.min().z();
    char& seen = column[static_cast<size_t>(c.y()) * geom.dims().x() + c.x()];
    if (z < 0.5 || z > 3.0 || seen) continue;
    seen = 1;
    occ.push_back({geom.center(c).x(), geom.center(c).y()});
  }
  s.extra["occupied_xy"] = occ;
}

}  // namespace

TrialOutcome run_trial(const World& world, const std::string& objective_name, uint64_t seed,
                       const TrialConfig& config) {
  config.validate();
  world.validate();
  return TrialRun(world, objective_name, seed, config).run();
}

Eigen::Vector3d trial_start_position(const World& world, const RayScene& scene, uint64_t seed,
                                     const TrialConfig& config) {
  return sample_robot_start(world, scene, config.planner.collision.robot_radius + config.start_clearance, mix(seed, 1));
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
