#include "coexplore/experiments/replay.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <stdexcept>

#include "coexplore/base/atomic_file.h"
#include "coexplore/base/config_file.h"
#include "coexplore/io/map_writers.h"
#include "coexplore/objective/params.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace fs = std::filesystem;

ReplayConfig load_replay_config(const fs::path& path) {
  ConfigFile file(path);
  ReplayConfig c;
  c.objective_camera_from_sequence = !file.section("robot").has("camera");
  c.engine = parse_explorer_config(file);
  const ConfigSection r = file.section("replay");
  r.check_keys({"objective", "max_pose_gap"});
  c.objective = r.get("objective", c.objective);
  r.child("objective").checked([&] { check_objective_name(c.objective); });
  c.max_pose_gap = r.get("max_pose_gap", c.max_pose_gap);
  if (!(c.max_pose_gap >= 0.0 && std::isfinite(c.max_pose_gap))) {
    r.fail("max_pose_gap", fmt::format("must be >= 0 s, got {}", c.max_pose_gap));
  }
  finish_explorer_config(file);
  return c;
}

namespace {

// state.txt's sample at t (within 1 us), if any.
const RobotState* state_sample_at(const std::vector<StampedState>& states, double t) {
  constexpr double kSameStamp = 1e-6;
  const auto it = std::lower_bound(states.begin(), states.end(), t - kSameStamp,
                                   [](const StampedState& s, double v) { return s.t < v; });
  return it != states.end() && std::fabs(it->t - t) <= kSameStamp ? &it->state : nullptr;
}

}  // namespace

std::optional<RobotState> recorded_robot_state(const PoseStream& poses, const std::vector<StampedState>& states,
                                               double t, double max_pose_gap) {
  if (const RobotState* s = state_sample_at(states, t)) return *s;
  const std::optional<StampedPose> pose = poses.at(t, max_pose_gap);
  if (!pose) return std::nullopt;
  RobotState s = RobotState::At(pose->position, camera_yaw(pose->isometry()));
  const auto [a, b] = poses.neighbours(t);
  if (a != b) {
    const StampedPose& pa = poses.samples()[a];
    const StampedPose& pb = poses.samples()[b];
    const double dt = pb.t - pa.t;
    const Eigen::Vector3d v = (pb.position - pa.position) / dt;
    s.v_x = v.x() * std::cos(s.yaw) + v.y() * std::sin(s.yaw);
    s.v_z = v.z();
    s.yaw_rate = std::remainder(camera_yaw(pb.isometry()) - camera_yaw(pa.isometry()), 2.0 * M_PI) / dt;
  }
  return s;
}

nlohmann::json ReplayResult::stats() const {
  nlohmann::json j = explorer->stats();
  j["replay"] = counts;
  return j;
}

namespace {

// A frame of a sequence with its pose, and the frames skipped for want of one.
struct PosedFrames {
  std::vector<std::pair<const DepthEntry*, StampedPose>> frames;
  int64_t outside = 0, gap = 0;
};

PosedFrames posed_frames(const Sequence& seq, double max_gap, const GridGeometry& grid, const char* who) {
  PosedFrames out;
  for (const DepthEntry& e : seq.frames) {
    const PoseMiss miss = seq.poses.miss(e.t, max_gap);
    if (miss != PoseMiss::kNone) {
      ++(miss == PoseMiss::kOutside ? out.outside : out.gap);
      continue;
    }
    const StampedPose pose = *seq.poses.at(e.t, max_gap);
    const Eigen::Vector3d& p = pose.position;
    if (!grid.contains(p)) {
      throw std::runtime_error(fmt::format("{}:{}: the {} camera at ({}, {}, {}) at t = {} lies outside the grid "
                                           "[{}, {}, {}] - [{}, {}, {}]",
                                           (seq.dir / "depth.txt").string(), e.line, who, p.x(), p.y(), p.z(), e.t,
                                           grid.min().x(), grid.min().y(), grid.min().z(), grid.max().x(),
                                           grid.max().y(), grid.max().z()));
    }
    out.frames.emplace_back(&e, pose);
  }
  return out;
}

// The camera a sequence's images are read with: its intrinsics, the sensor's ranges and downsampling.
DepthCamera sequence_camera(const Sequence& seq, const SensorConfig& sensor) {
  return DepthCamera(seq.camera.intrinsics, sensor.camera.min_range(), sensor.camera.max_range(),
                     sensor.camera.downsample());
}

nlohmann::json frame_counts(const Sequence& seq, const PosedFrames& p, int64_t fused) {
  return {{"frames", seq.frames.size()},
          {"fused", fused},
          {"skipped_outside_poses", p.outside},
          {"skipped_pose_gap", p.gap}};
}

// The order of events at one stamp.
enum Kind { kHumanView = 0, kPlan = 1, kRow = 2, kRobotFrame = 3 };
struct Event {
  double t;
  Kind kind;
  size_t index;
};

}  // namespace

namespace {

// One replay: the event schedule, then each event through the engine.
class ReplayRun {
 public:
  ReplayRun(const ReplayConfig& config, const Sequence& human, const Sequence& robot);
  ReplayResult run(const ReplayProgress& progress);

 private:
  void schedule();
  void fuse(const Sequence& seq, const std::pair<const DepthEntry*, StampedPose>& frame, bool is_human);
  void plan(double t, const std::optional<RobotState>& state);
  nlohmann::json counts() const;

  const ReplayConfig& config_;
  const Sequence &human_, &robot_;
  ExplorerConfig engine_;
  DepthCamera human_cam_, robot_cam_;
  PosedFrames hf_, rf_;
  std::vector<StampedState> states_;  // robot/state.txt, if the sequence has one
  std::vector<Event> events_;
  double t0_ = 0, t_end_ = 0;
  ReplayResult out_;
  RobotState last_;  // the newest row's or plan's state: a row keeps it across a gap in the poses
  double last_plan_t_ = -INFINITY, last_plan_ms_ = 0.0;
  int64_t before_view_ = 0, human_fused_ = 0, robot_fused_ = 0;
  int64_t from_state_ = 0, from_poses_ = 0, no_pose_ = 0, invalid_ = 0;
  std::map<std::string, int64_t> outcomes_;
  std::string first_invalid_;
};

ExplorerConfig engine_for(const ReplayConfig& config, const Sequence& robot) {
  check_objective_name(config.objective);
  ExplorerConfig engine = config.engine;
  if (config.objective_camera_from_sequence) engine.map.robot.camera = sequence_camera(robot, engine.map.robot);
  return engine;
}

ReplayRun::ReplayRun(const ReplayConfig& config, const Sequence& human, const Sequence& robot)
    : config_(config),
      human_(human),
      robot_(robot),
      engine_(engine_for(config, robot)),
      human_cam_(sequence_camera(human, engine_.map.human)),
      robot_cam_(sequence_camera(robot, engine_.map.robot)) {
  const GridGeometry grid = engine_.map.grid.geometry();
  hf_ = posed_frames(human, config.max_pose_gap, grid, "human");
  rf_ = posed_frames(robot, config.max_pose_gap, grid, "robot");
  states_ = read_robot_states(robot.dir / kStateFileName).value_or(std::vector<StampedState>{});
  schedule();
}

// Human views and robot frames at their stamps; plans at the planning rate
// and rows every second from the first robot frame at or after the first
// view until the robot's last frame (rows: one mapping period on).
void ReplayRun::schedule() {
  for (const auto* f : {&hf_, &rf_}) {
    if (f->frames.empty()) {
      throw std::runtime_error(fmt::format("{}: no frame lies within the pose stream (max_pose_gap {} s)",
                                           (f == &hf_ ? human_ : robot_).dir.string(), config_.max_pose_gap));
    }
  }
  const double first_view = hf_.frames.front().second.t;
  for (size_t i = 0; i < hf_.frames.size(); ++i) events_.push_back({hf_.frames[i].second.t, kHumanView, i});
  for (size_t i = 0; i < rf_.frames.size(); ++i) {
    // The engine fuses robot frames only once an ROI exists: earlier ones
    // wait for the first view (then go in with their own stamps, in order).
    const double t = rf_.frames[i].second.t;
    before_view_ += t < first_view;
    events_.push_back({std::max(t, first_view), kRobotFrame, i});
  }
  const StampedPose& first = rf_.frames.front().second;
  t0_ = std::max(first.t, first_view);  // both streams have begun
  t_end_ = rf_.frames.back().second.t;
  last_ = RobotState::At(first.position, camera_yaw(first.isometry()));
  const double rate = engine_.planner.planning_rate_hz;
  for (int64_t n = 0; t0_ + static_cast<double>(n) / rate <= t_end_; ++n) {
    events_.push_back({t0_ + static_cast<double>(n) / rate, kPlan, static_cast<size_t>(n)});
  }
  for (int64_t n = 0; t0_ + static_cast<double>(n) <= t_end_ + engine_.planner.mapping_period() + 1e-6; ++n) {
    events_.push_back({t0_ + static_cast<double>(n), kRow, static_cast<size_t>(n)});
  }
  std::stable_sort(events_.begin(), events_.end(),
                   [](const Event& a, const Event& b) { return a.t < b.t || (a.t == b.t && a.kind < b.kind); });
}

void ReplayRun::fuse(const Sequence& seq, const std::pair<const DepthEntry*, StampedPose>& f, bool is_human) {
  const DepthImage depth = seq.read_depth(*f.first);
  try {
    if (is_human) {
      out_.explorer->add_human_view(f.second.t, f.second.isometry(), depth, human_cam_);
    } else {
      out_.explorer->add_robot_frame(f.second.t, f.second.isometry(), depth, robot_cam_);
    }
  } catch (const std::exception& err) {
    throw std::runtime_error(fmt::format("{}:{}: {}", (seq.dir / "depth.txt").string(), f.first->line, err.what()));
  }
}

void ReplayRun::plan(double t, const std::optional<RobotState>& s) {
  if (!s) {
    ++no_pose_;
    return;
  }
  PlanRow row{t, s->position.x(), s->position.y(), s->position.z(), s->yaw, -1, "", NAN, 0.0};
  ++(state_sample_at(states_, t) ? from_state_ : from_poses_);
  try {
    const Plan p = out_.explorer->plan(t, *s);
    row.chosen = p.library_index;
    row.outcome = to_string(p.outcome());
    row.score = p.score();
    row.plan_ms = last_plan_ms_ = p.planning_ms();
    last_plan_t_ = t;
  } catch (const std::invalid_argument& err) {
    // A recorded pose the planner cannot start from (in a cell the map holds
    // occupied, outside the map): listed, not planned.
    row.outcome = "invalid_state";
    if (invalid_++ == 0) first_invalid_ = err.what();
  }
  ++outcomes_[row.outcome];
  out_.plans.push_back(row);
}

ReplayResult ReplayRun::run(const ReplayProgress& progress) {
  out_.explorer = std::make_unique<Explorer>(engine_, config_.objective);
  for (size_t k = 0; k < events_.size(); ++k) {
    const Event& e = events_[k];
    if (e.kind == kHumanView) {
      fuse(human_, hf_.frames[e.index], true);
      ++human_fused_;
    } else if (e.kind == kRobotFrame) {
      fuse(robot_, rf_.frames[e.index], false);
      ++robot_fused_;
    } else {
      const std::optional<RobotState> s = recorded_robot_state(robot_.poses, states_, e.t, config_.max_pose_gap);
      if (s) last_ = *s;
      if (e.kind == kPlan) {
        plan(e.t, s);
      } else {
        const OccupancyGrid& map = out_.explorer->map();
        out_.series.push_back({e.t, map.roi_entropy_bits(), map.map_entropy_bits(), last_.position.x(),
                               last_.position.y(), last_.position.z(), last_.yaw,
                               e.t == last_plan_t_ ? last_plan_ms_ : 0.0});
      }
    }
    if (progress) progress(k + 1, events_.size());
  }
  out_.counts = counts();
  return std::move(out_);
}

nlohmann::json ReplayRun::counts() const {
  nlohmann::json c = {{"objective", config_.objective},
                      {"max_pose_gap", config_.max_pose_gap},
                      {"t_start", t0_},
                      {"t_end", t_end_},
                      {"human", frame_counts(human_, hf_, human_fused_)},
                      {"robot", frame_counts(robot_, rf_, robot_fused_)},
                      {"plans",
                       {{"rows", out_.plans.size()},
                        {"from_recorded_state", from_state_},
                        {"from_poses", from_poses_},
                        {"skipped_no_pose", no_pose_},
                        {"invalid_state", invalid_},
                        {"first_invalid_state", first_invalid_},
                        {"outcomes", outcomes_}}}};
  c["robot"]["deferred_to_first_view"] = before_view_;
  return c;
}

}  // namespace

ReplayResult run_replay(const ReplayConfig& config, const Sequence& human, const Sequence& robot,
                        const ReplayProgress& progress) {
  return ReplayRun(config, human, robot).run(progress);
}

void write_replay_outputs(const ReplayResult& r, const fs::path& dir) {
  AtomicFileSet files;
  stage_map_outputs(files, r.explorer->map(), r.stats(), dir);
  files.stage(dir / "plans.csv", [&](std::ostream& o) { o << plans_csv(r.plans); });
  files.stage(dir / "timeseries.csv", [&](std::ostream& o) { o << timeseries_csv(r.series); });
  files.commit();
}

}  // namespace coexplore
