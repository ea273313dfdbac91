#include "coexplore/experiments/replay.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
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

std::optional<ReplayState> recorded_robot_state(const PoseStream& poses, const std::vector<StampedState>& states,
                                                double t, double max_pose_gap) {
  if (const RobotState* s = state_sample_at(states, t)) return ReplayState{*s, StateSource::kStateFile};
  const std::optional<StampedPose> pose = poses.at(t, max_pose_gap);
  if (!pose) return std::nullopt;
  ReplayState out{RobotState::At(pose->position, camera_yaw(pose->isometry())), StateSource::kPosesAtRest};
  RobotState& s = out.state;
  const auto [a, b] = poses.neighbours(t, max_pose_gap);
  if (a != b) {
    const StampedPose& pa = poses.samples()[a];
    const StampedPose& pb = poses.samples()[b];
    const double dt = pb.t - pa.t;
    const Eigen::Vector3d v = (pb.position - pa.position) / dt;
    s.v_x = v.x() * std::cos(s.yaw) + v.y() * std::sin(s.yaw);
    s.v_z = v.z();
    s.yaw_rate = std::remainder(camera_yaw(pb.isometry()) - camera_yaw(pa.isometry()), 2.0 * M_PI) / dt;
    out.source = pa.t < t && t < pb.t ? StateSource::kPoses : StateSource::kPosesOneSided;
  }
  return out;
}

nlohmann::json ReplayResult::stats() const {
  nlohmann::json j = explorer->stats();
  j["replay"] = counts;
  return j;
}

std::string skipped_summary(const nlohmann::json& counts) {
  std::string out;
  for (const auto& [key, n] : counts.items()) {
    if (key.rfind("skipped_", 0) != 0 || n.get<int64_t>() == 0) continue;
    out += fmt::format("{}{} {}", out.empty() ? "" : ", ", n.get<int64_t>(), key.substr(8));
  }
  return out;
}

namespace {

// A recording's intrinsics with the sensor's ranges and downsampling.
DepthCamera sensor_camera(const Intrinsics& k, const SensorConfig& sensor) {
  return DepthCamera(k, sensor.camera.min_range(), sensor.camera.max_range(), sensor.camera.downsample());
}

// A sequence's frames that have a pose; the others counted by reason.
ReplayStream sequence_stream(const Sequence& seq, double max_gap, const SensorConfig& sensor) {
  ReplayStream out;
  out.source = (seq.dir / "depth.txt").string();
  out.total = static_cast<int64_t>(seq.frames.size());
  int64_t outside = 0, gap = 0;
  for (size_t i = 0; i < seq.frames.size(); ++i) {
    const DepthEntry& e = seq.frames[i];
    const PoseMiss miss = seq.poses.miss(e.t, max_gap);
    if (miss != PoseMiss::kNone) {
      ++(miss == PoseMiss::kOutside ? outside : gap);
      continue;
    }
    out.frames.push_back({*seq.poses.at(e.t, max_gap), e.line, i});
  }
  out.skipped = {{"skipped_outside_poses", outside}, {"skipped_pose_gap", gap}};
  const DepthCamera camera = sensor_camera(seq.camera.intrinsics, sensor);
  out.read = [&seq, camera](const ReplayFrame& f) { return ReplayImage{seq.read_depth(seq.frames[f.key]), camera}; };
  return out;
}

}  // namespace

ReplayInput sequence_replay_input(const ReplayConfig& config, const Sequence& human, const Sequence& robot) {
  ReplayInput in;
  in.human = sequence_stream(human, config.max_pose_gap, config.engine.map.human);
  in.robot = sequence_stream(robot, config.max_pose_gap, config.engine.map.robot);
  in.robot_poses = robot.poses;
  in.robot_states = read_robot_states(robot.dir / kStateFileName).value_or(std::vector<StampedState>{});
  in.plan_stamps = read_plan_stamps(robot.dir / kPlanFileName);
  in.robot_camera = sensor_camera(robot.camera.intrinsics, config.engine.map.robot);
  return in;
}

ReplayResult run_replay(const ReplayConfig& config, const Sequence& human, const Sequence& robot,
                        const ReplayProgress& progress) {
  return run_replay(config, sequence_replay_input(config, human, robot), progress);
}

void write_replay_outputs(const ReplayResult& r, const fs::path& dir) {
  AtomicFileSet files;
  stage_map_outputs(files, r.explorer->map(), r.stats(), dir);
  files.stage(dir / "plans.csv", [&](std::ostream& o) { o << plans_csv(r.plans); });
  files.stage(dir / "timeseries.csv", [&](std::ostream& o) { o << timeseries_csv(r.series); });
  files.commit();
}

}  // namespace coexplore
