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
  for (const char* other : {"sim", "study"}) file.allow(other);  // as `coexplore map` accepts them
  file.finish();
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

ReplayResult run_replay(const ReplayConfig& config, const Sequence& human, const Sequence& robot,
                        const ReplayProgress& progress) {
  check_objective_name(config.objective);
  ExplorerConfig engine = config.engine;
  if (config.objective_camera_from_sequence) engine.map.robot.camera = sequence_camera(robot, engine.map.robot);
  const GridGeometry grid = engine.map.grid.geometry();
  const DepthCamera human_cam = sequence_camera(human, engine.map.human);
  const DepthCamera robot_cam = sequence_camera(robot, engine.map.robot);
  const PosedFrames hf = posed_frames(human, config.max_pose_gap, grid, "human");
  const PosedFrames rf = posed_frames(robot, config.max_pose_gap, grid, "robot");
  if (hf.frames.empty()) {
    throw std::runtime_error(fmt::format("{}: no frame lies within the pose stream (max_pose_gap {} s)",
                                         human.dir.string(), config.max_pose_gap));
  }
  const double first_view = hf.frames.front().second.t;
  std::vector<Event> events;
  for (size_t i = 0; i < hf.frames.size(); ++i) events.push_back({hf.frames[i].second.t, kHumanView, i});
  int64_t before_view = 0;
  for (size_t i = 0; i < rf.frames.size(); ++i) {
    if (rf.frames[i].second.t < first_view) {
      ++before_view;  // the engine fuses robot frames only once the human has marked an ROI
    } else {
      events.push_back({rf.frames[i].second.t, kRobotFrame, i});
    }
  }
  if (static_cast<size_t>(before_view) == rf.frames.size()) {
    throw std::runtime_error(fmt::format("{}: no frame within the pose stream at or after the human's first view "
                                         "(t = {})",
                                         robot.dir.string(), first_view));
  }
  // Plans at the planning rate and rows every second, from the first moment
  // both streams run until the robot's last frame (rows: one mapping period on).
  const std::optional<std::vector<StampedState>> recorded = read_robot_states(robot.dir / kStateFileName);
  const std::vector<StampedState> states = recorded.value_or(std::vector<StampedState>{});
  const auto first_robot = std::find_if(rf.frames.begin(), rf.frames.end(),
                                        [&](const auto& f) { return f.second.t >= first_view; });
  const double t0 = first_robot->second.t;
  const double t_end = rf.frames.back().second.t;
  const double rate = engine.planner.planning_rate_hz;
  for (int64_t n = 0; t0 + static_cast<double>(n) / rate <= t_end; ++n) {
    events.push_back({t0 + static_cast<double>(n) / rate, kPlan, static_cast<size_t>(n)});
  }
  for (int64_t n = 0; t0 + static_cast<double>(n) <= t_end + engine.planner.mapping_period() + 1e-6; ++n) {
    events.push_back({t0 + static_cast<double>(n), kRow, static_cast<size_t>(n)});
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.t < b.t || (a.t == b.t && a.kind < b.kind); });

  ReplayResult out;
  // The state of the newest row or plan: a row keeps it across a gap in the poses.
  RobotState last = RobotState::At(first_robot->second.position, camera_yaw(first_robot->second.isometry()));
  out.explorer = std::make_unique<Explorer>(engine, config.objective);
  Explorer& ex = *out.explorer;
  int64_t human_fused = 0, robot_fused = 0, from_state = 0, from_poses = 0, no_pose = 0, invalid = 0;
  std::map<std::string, int64_t> outcomes;
  std::string first_invalid;
  double last_plan_t = -INFINITY, last_plan_ms = 0.0;
  auto fuse = [&](const Sequence& seq, const std::pair<const DepthEntry*, StampedPose>& f, bool is_human) {
    const DepthImage depth = seq.read_depth(*f.first);
    try {
      if (is_human) {
        ex.add_human_view(f.second.t, f.second.isometry(), depth, human_cam);
      } else {
        ex.add_robot_frame(f.second.t, f.second.isometry(), depth, robot_cam);
      }
    } catch (const std::exception& err) {
      throw std::runtime_error(fmt::format("{}:{}: {}", (seq.dir / "depth.txt").string(), f.first->line, err.what()));
    }
  };
  for (size_t k = 0; k < events.size(); ++k) {
    const Event& e = events[k];
    if (e.kind == kHumanView) {
      fuse(human, hf.frames[e.index], true);
      ++human_fused;
    } else if (e.kind == kRobotFrame) {
      fuse(robot, rf.frames[e.index], false);
      ++robot_fused;
    } else {
      const std::optional<RobotState> s = recorded_robot_state(robot.poses, states, e.t, config.max_pose_gap);
      if (s) last = *s;
      if (e.kind == kRow) {
        const OccupancyGrid& map = ex.map();
        out.series.push_back({e.t, map.roi_entropy_bits(), map.map_entropy_bits(), last.position.x(),
                              last.position.y(), last.position.z(), last.yaw, e.t == last_plan_t ? last_plan_ms : 0.0});
      } else if (!s) {
        ++no_pose;
      } else {
        PlanRow row{e.t, s->position.x(), s->position.y(), s->position.z(), s->yaw, -1, "", NAN, 0.0};
        ++(state_sample_at(states, e.t) ? from_state : from_poses);
        try {
          const Plan p = ex.plan(e.t, *s);
          row.chosen = p.library_index;
          row.outcome = to_string(p.outcome());
          row.score = p.score();
          row.plan_ms = p.planning_ms();
          last_plan_t = e.t;
          last_plan_ms = p.planning_ms();
        } catch (const std::invalid_argument& err) {
          // A recorded pose the planner cannot start from (in a cell the map
          // holds occupied, outside the map): listed, not planned.
          row.outcome = "invalid_state";
          if (invalid++ == 0) first_invalid = err.what();
        }
        ++outcomes[row.outcome];
        out.plans.push_back(row);
      }
    }
    if (progress) progress(k + 1, events.size());
  }
  out.counts = {{"objective", config.objective},
                {"max_pose_gap", config.max_pose_gap},
                {"t_start", t0},
                {"t_end", t_end},
                {"human", frame_counts(human, hf, human_fused)},
                {"robot", frame_counts(robot, rf, robot_fused)},
                {"plans",
                 {{"rows", out.plans.size()},
                  {"from_recorded_state", from_state},
                  {"from_poses", from_poses},
                  {"skipped_no_pose", no_pose},
                  {"invalid_state", invalid},
                  {"first_invalid_state", first_invalid},
                  {"outcomes", outcomes}}}};
  out.counts["robot"]["skipped_before_first_view"] = before_view;
  return out;
}

void write_replay_outputs(const ReplayResult& r, const fs::path& dir) {
  AtomicFileSet files;
  stage_map_outputs(files, r.explorer->map(), r.stats(), dir);
  files.stage(dir / "plans.csv", [&](std::ostream& o) { o << plans_csv(r.plans); });
  files.stage(dir / "timeseries.csv", [&](std::ostream& o) { o << timeseries_csv(r.series); });
  files.commit();
}

}  // namespace coexplore
