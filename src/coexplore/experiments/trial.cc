#include "coexplore/experiments/trial.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <map>
#include <optional>
#include <stdexcept>

#include "coexplore/base/allocation.h"
#include "coexplore/base/atomic_file.h"
#include "coexplore/io/map_writers.h"
#include "coexplore/io/point_cloud.h"
#include "coexplore/engine/explorer.h"
#include "coexplore/experiments/human_views.h"
#include "coexplore/experiments/trial_metrics.h"
#include "coexplore/experiments/trial_recording.h"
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

// 10^9 mapping steps: 3 years of simulated time at 10 Hz.
constexpr double kMaxTrialSteps = 1e9;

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
  for (const auto& [env, walk] : human_walks) walk.validate();
  robot.model.validate();
  human.model.validate();
  robot_sim.validate();
  human_sim.validate();
  objective.validate();
  planner.validate();
  // The trial loop counts whole mapping steps: at least one, and a count llround can hold.
  const double steps = duration_s * planner.mapping_rate_hz;
  if (!(steps >= 1.0 && steps <= kMaxTrialSteps)) {
    throw std::invalid_argument(fmt::format("trial duration {} s is {} mapping steps at {} Hz (from 1 to {:.0e})",
                                            duration_s, steps, planner.mapping_rate_hz, kMaxTrialSteps));
  }
  if (std::fabs(planner.mapping_rate_hz - std::round(planner.mapping_rate_hz)) > 1e-9 ||
      planner.planning_rate_hz > planner.mapping_rate_hz) {
    throw std::invalid_argument(fmt::format(
        "mapping rate ({} Hz) must be a whole number of Hz and at least the planning rate ({} Hz)",
        planner.mapping_rate_hz, planner.planning_rate_hz));
  }
  if (const std::string problem = view_interval_problem(); !problem.empty()) {
    throw std::invalid_argument("human_view_interval_s " + problem);
  }
}

std::string TrialConfig::view_interval_problem() const {
  // A view at most every mapping step (a finer interval would only count steps).
  const double every = human_view_interval_s, period = planner.mapping_period();
  if (std::isfinite(every) && (every == 0.0 || every >= period * (1.0 - 1e-9))) return "";
  return fmt::format("must be 0 (a single view) or at least one mapping period ({} s), got {}", period, every);
}

const HumanWalk& TrialConfig::walk_for(const std::string& env) const {
  static const HumanWalk kStill;
  auto it = human_walks.find(env);
  if (it == human_walks.end()) it = human_walks.find("");
  return it == human_walks.end() ? kStill : it->second;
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

uint64_t trial_stream_seed(uint64_t seed, uint64_t stream) { return mix(seed, stream); }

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

// How far (m) the human's walk must keep its head from the world's geometry.
constexpr double kHumanClearance = 0.3;

// One trial in simulated time: the simulator renders the frames, the engine
// maps and plans, the trial flies the committed motion and keeps the metrics.
class TrialRun {
 public:
  TrialRun(const World& world, const std::string& objective, uint64_t seed, const TrialConfig& config,
           const std::filesystem::path& record_dir)
      : world_(world),
        objective_(objective),
        seed_(seed),
        config_(config),
        scene_(world.mesh),
        explorer_(config.explorer_config(world), objective),
        human_cam_(config.human.camera, config.human_sim),
        robot_cam_(config.robot.camera, config.robot_sim),
        rate_(static_cast<int>(std::lround(config.planner.mapping_rate_hz))),
        steps_per_plan_(config.planner.mapping_rate_hz / config.planner.planning_rate_hz) {
    if (!record_dir.empty()) {
      if (config.robot_sim.extra_downsample != 1) {
        throw std::invalid_argument(fmt::format("trial.robot_extra_downsample is {}: a recording holds whole camera "
                                                "images, so recording needs 1",
                                                config.robot_sim.extra_downsample));
      }
      recorder_ = std::make_unique<TrialRecorder>(record_dir, explorer_.config(), objective);
    }
  }

  TrialOutcome run();

 private:
  void schedule_views();
  void human_view(size_t j, double t);
  void place_robot();
  // Plan n is made at the first mapping step at or after n planning periods
  // (every steps_per_plan_-th step when that is a whole number).
  int64_t plan_step(int64_t n) const {
    return static_cast<int64_t>(std::ceil(static_cast<double>(n) * steps_per_plan_ - 1e-9));
  }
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
  const int rate_;
  const double steps_per_plan_;  // >= 1, not necessarily whole
  int64_t plans_ = 0;            // plans made so far
  TrialOutcome out_;
  RobotState state_;
  std::optional<EarlyOccludedDistance> early_;
  std::optional<RoiHalfTime> half_time_;
  RoiDwell dwell_;
  double this_plan_ms_ = 0;
  std::vector<double> plan_ms_;
  std::map<std::string, int64_t> outcomes_, blocked_;  // diagnostics: plan outcomes, forward feasibility
  std::vector<Eigen::Vector3f> frame_;
  std::unique_ptr<TrialRecorder> recorder_;
  std::optional<HumanPath> walk_;
  std::vector<int64_t> view_steps_;  // the mapping steps of the human's views, 0 first
  size_t next_view_ = 1;
  std::optional<HumanViewTracker> views_;  // only with a walk or more than the single view
};

// The views' mapping steps: t = 0, then every human_view_interval_s seconds
// while the trial runs. A walk must stay clear of the world.
void TrialRun::schedule_views() {
  const HumanWalk& walk = config_.walk_for(world_.name);
  if (!walk.empty()) {
    walk_.emplace(walk, world_.human_pose);
    walk_->check_inside(world_.box);  // before check_clear, whose samples grow with the length
    walk_->check_clear(scene_, kHumanClearance);
  }
  view_steps_ = {0};
  const double every = config_.human_view_interval_s;
  const int64_t steps = std::llround(config_.duration_s * rate_);
  for (int64_t j = 1; every > 0; ++j) {
    const int64_t k = std::llround(static_cast<double>(j) * every * rate_);
    if (k >= steps) break;
    if (k > view_steps_.back()) view_steps_.push_back(k);
  }
  if (view_steps_.size() > 1 || walk_) views_.emplace();
}

// View j at t marks its frustum as ROI and is fused. View 0 at t = 0 is the
// paper's single view (its seed stream unchanged); later ones draw their own.
void TrialRun::human_view(size_t j, double t) {
  const Eigen::Isometry3d pose = walk_ ? walk_->pose_at(t) : world_.human_pose;
  const uint64_t seed = j == 0 ? mix(seed_, 2) : mix(mix(seed_, 3), j);
  if (views_) views_->before_view(explorer_.map(), t);
  FrameReport r;
  if (recorder_) {
    const RecordedFrame f = recorder_->human_view(t, pose, human_cam_.render_depth(scene_, pose, seed));
    r = explorer_.add_human_view(t, f.pose, f.depth, *f.camera);
  } else {
    const auto points = human_cam_.capture(scene_, pose, seed);
    r = explorer_.add_human_view(t, pose, points, PointFrame::kWorld);
  }
  if (views_) views_->after_view(explorer_.map(), t, pose, explorer_.roi_views().back(), r.roi_marked);
  if (j == 0) early_.emplace(explorer_.map(), world_.human_position());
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
  if (recorder_) recorder_->plan(t);
  const Plan plan = explorer_.plan(t, state_);
  out_.plans.push_back({t, state_.position.x(), state_.position.y(), state_.position.z(), state_.yaw,
                        plan.library_index, to_string(plan.outcome()), plan.score(), plan.planning_ms()});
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
  if (views_) views_->add_second(map, t, state_.position);
  half_time_->add_second(t, map.roi_entropy_bits());
  early_->add_second(map);
}

// The robot's frame taken at t.
void TrialRun::robot_frame(int64_t k, double t) {
  const Eigen::Isometry3d pose = camera_pose_from_yaw(state_.position, state_.yaw);
  const uint64_t seed = mix(seed_, 1000 + static_cast<uint64_t>(k));
  if (recorder_) {
    const RecordedFrame f = recorder_->robot_frame(robot_cam_.render_depth(scene_, pose, seed));
    explorer_.add_robot_frame(t, f.pose, f.depth, *f.camera);
    return;
  }
  robot_cam_.capture(scene_, pose, seed, frame_);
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
  schedule_views();
  human_view(0, 0.0);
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
    if (recorder_) recorder_->robot_state(t, state_);
    if (next_view_ < view_steps_.size() && view_steps_[next_view_] == k) human_view(next_view_++, t);
    if (k == plan_step(plans_) && k < steps) {
      replan(t);
      ++plans_;
    }
    if (k % rate_ == 0) record_second(k, t);
    out_.trajectory.push_back(state_.position.cast<float>());
    if (k == steps) break;
    robot_frame(k, t);
    fly(t);
  }
  summarise();
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  out_.map = naming_out_of_memory("the trial's copy of its final map",
                                  [&] { return std::make_unique<OccupancyGrid>(explorer_.map()); });
  out_.stats = explorer_.stats();
  if (recorder_) recorder_->finish();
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
  // For the top-down figure: the human's FoV polygon (and with a moving human
  // the path and every view) and the occupied columns at the end (unique xy
  // of occupied cells between 0.5 m and 3 m up).
  s.extra["human_fov_xy"] = roi_footprint_xy(explorer_.roi_views().front());
  if (views_) {
    const nlohmann::json views = views_->to_json();
    for (const auto& [key, value] : views.items()) s.extra[key] = value;
    nlohmann::json path = nlohmann::json::array();
    for (const Eigen::Vector3d& p : walk_ ? walk_->points() : std::vector<Eigen::Vector3d>{world_.human_position()})
      path.push_back({p.x(), p.y()});
    s.extra["human_path_xy"] = path;
  }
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
                       const TrialConfig& config, const std::filesystem::path& record_dir) {
  config.validate();
  world.validate();
  return TrialRun(world, objective_name, seed, config, record_dir).run();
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
  files.stage(dir / "plans.csv", [&](std::ostream& o) { o << plans_csv(outcome.plans); });
  files.stage(dir / "map.bt", [&](std::ostream& o) { write_octomap_bt(o, map); });
  files.stage(dir / "map.ply", [&](std::ostream& o) { write_ply(o, occupied, PlyFormat::kBinaryLittleEndian); });
  files.stage(dir / "trajectory.ply",
              [&](std::ostream& o) { write_ply(o, outcome.trajectory, PlyFormat::kBinaryLittleEndian); });
  files.commit();
}

}  // namespace coexplore
