#include "coexplore/ros/lockstep_sim.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "coexplore/base/atomic_file.h"
#include "coexplore/experiments/trial.h"
#include "coexplore/io/point_cloud.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace {

SimCameraOptions exact_camera(const SensorConfig& sensor) {
  SimCameraOptions o;
  o.no_return = sensor.no_return;
  return o;
}

int whole(double v, const char* what) {
  if (!(v > 0 && std::fabs(v - std::round(v)) <= 1e-9 && v < 1e6)) {
    throw std::invalid_argument(fmt::format("{} must be a positive whole number, got {}", what, v));
  }
  return static_cast<int>(std::lround(v));
}

}  // namespace

LockstepSim::LockstepSim(World world, const ExplorerConfig& config, LockstepSimOptions options)
    : world_(std::move(world)),
      config_(config),
      options_(std::move(options)),
      scene_((world_.validate(), world_.mesh)),
      human_cam_(config.map.human.camera, exact_camera(config.map.human)),
      robot_cam_(config.map.robot.camera, exact_camera(config.map.robot)) {
  config_.validate();
  if (!(options_.duration_s > 0 && std::isfinite(options_.duration_s))) {
    throw std::invalid_argument(fmt::format("duration must be positive, got {} s", options_.duration_s));
  }
  if (!(options_.start_clearance >= 0)) {
    throw std::invalid_argument(fmt::format("start_clearance must be >= 0, got {}", options_.start_clearance));
  }
  const PlannerConfig& p = config_.planner;
  rate_ = whole(p.mapping_rate_hz, "the mapping rate (Hz)");
  plan_every_ = whole(p.mapping_rate_hz / p.planning_rate_hz, "the mapping rate over the planning rate");
  steps_ = std::llround(options_.duration_s * rate_);
  TrialConfig trial;  // only what trial_start_position reads
  trial.planner = p;
  trial.start_clearance = options_.start_clearance;
  state_ = RobotState::At(trial_start_position(world_, scene_, options_.seed, trial), world_.human_yaw());
  states_.push_back(state_);
  trajectory_.push_back(state_.position.cast<float>());
  seconds_.assign(static_cast<size_t>(std::floor(options_.duration_s)) + 1, nullptr);
}

Eigen::Isometry3d LockstepSim::robot_camera_pose() const {
  return camera_pose_from_yaw(state_.position, state_.yaw);
}

DepthFrame LockstepSim::human_view() const {
  return DepthFrame{0.0, world_.human_pose, human_cam_.render_depth(scene_, world_.human_pose), human_cam_.camera()};
}

DepthFrame LockstepSim::robot_frame(int64_t k) const {
  const Eigen::Isometry3d pose = robot_camera_pose();
  return DepthFrame{time(k), pose, robot_cam_.render_depth(scene_, pose), robot_cam_.camera()};
}

void LockstepSim::fly(int64_t k, std::span<const TimedState> plan) {
  if (k < 0 || k >= steps_) throw std::invalid_argument(fmt::format("step {} is outside 0..{}", k, steps_ - 1));
  const double t = time(k + 1), half = 0.5 / rate_;
  RobotState next = state_;
  if (!plan.empty()) {
    next = RobotState::At(plan.back().state.position, plan.back().state.yaw);  // past the end: hover
    for (const TimedState& s : plan) {
      if (std::fabs(s.t - t) < half) {
        next = s.state;
        break;
      }
    }
  }
  distance_ += (next.position - state_.position).norm();
  state_ = next;
  if (scene_.sphere_contact(state_.position, config_.planner.collision.robot_radius)) ++collisions_;
  states_.push_back(state_);
  trajectory_.push_back(state_.position.cast<float>());
}

void LockstepSim::record_stats(const nlohmann::json& stats) {
  if (!stats.contains("t") || !stats["t"].is_number()) return;
  const double t = stats["t"].get<double>();
  const double s = std::round(t);
  if (std::fabs(t - s) > 1e-6 || s < 0 || s >= static_cast<double>(seconds_.size())) return;
  seconds_[static_cast<size_t>(s)] = stats;
}

const nlohmann::json* LockstepSim::stats_at(double t) const {
  const double s = std::round(t);
  if (s < 0 || s >= static_cast<double>(seconds_.size()) || seconds_[static_cast<size_t>(s)].is_null()) return nullptr;
  return &seconds_[static_cast<size_t>(s)];
}

TrialSummary LockstepSim::summary() const {
  TrialSummary s;
  s.env = world_.name;
  s.objective = options_.objective;
  s.seed = options_.seed;
  s.duration_s = options_.duration_s;
  s.collisions = collisions_;
  s.distance_m = distance_;
  const nlohmann::json* first = stats_at(0.0);
  const nlohmann::json* last = stats_at(options_.duration_s);
  if (first) {
    s.roi_entropy_initial = first->at("roi_entropy_bits").get<double>();
    s.map_entropy_initial = first->at("map_entropy_bits").get<double>();
  }
  if (last) {
    s.roi_entropy_final = last->at("roi_entropy_bits").get<double>();
    s.map_entropy_final = last->at("map_entropy_bits").get<double>();
  }
  s.extra["source"] = "coexplore_sim_node";
  s.extra["stats_seconds_received"] = std::count_if(seconds_.begin(), seconds_.end(), [](const auto& j) { return !j.is_null(); });
  if (last && last->contains("live")) s.extra["live"] = last->at("live");
  return s;
}

void LockstepSim::write_outputs(const std::filesystem::path& dir) const {
  std::vector<TimeSeriesRow> rows;
  for (size_t sec = 0; sec < seconds_.size(); ++sec) {
    const int64_t k = static_cast<int64_t>(sec) * rate_;
    if (seconds_[sec].is_null() || k >= static_cast<int64_t>(states_.size())) continue;
    const nlohmann::json& j = seconds_[sec];
    const RobotState& st = states_[static_cast<size_t>(k)];
    const nlohmann::json& plan = j.value("last_plan", nlohmann::json());
    const bool planned_now = plan.is_object() && std::fabs(plan.value("t", -1.0) - static_cast<double>(sec)) < 1e-6;
    rows.push_back({static_cast<double>(sec), j.at("roi_entropy_bits").get<double>(),
                    j.at("map_entropy_bits").get<double>(), st.position.x(), st.position.y(), st.position.z(), st.yaw,
                    planned_now ? plan.value("plan_ms", 0.0) : 0.0});
  }
  std::filesystem::create_directories(dir);
  AtomicFileSet files;
  files.stage(dir / "timeseries.csv", [&](std::ostream& o) { o << timeseries_csv(rows); });
  files.stage(dir / "trajectory.ply", [&](std::ostream& o) { write_ply(o, trajectory_, PlyFormat::kBinaryLittleEndian); });
  files.stage(dir / "summary.json", [&](std::ostream& o) { o << to_json(summary()).dump(2) << "\n"; });
  files.commit();
}

}  // namespace coexplore
