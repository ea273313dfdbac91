#include "coexplore/experiments/trial_recording.h"

#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/base/atomic_file.h"
#include "coexplore/engine/config_yaml.h"
#include "coexplore/io/depth_png.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {
namespace fs = std::filesystem;

std::optional<std::vector<StampedState>> read_robot_states(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  static const char* const kFields[] = {"timestamp", "x", "y", "z", "yaw", "v_x", "v_z",
                                        "yaw_rate", "a_x", "a_z", "yaw_accel"};
  std::vector<StampedState> out;
  for (const StampedRow& r : read_stamped_table(file, kFields)) {
    const std::vector<double>& v = r.values;
    StampedState s;
    s.t = v[0];
    s.state.position = {v[1], v[2], v[3]};
    s.state.yaw = v[4];
    s.state.v_x = v[5];
    s.state.v_z = v[6];
    s.state.yaw_rate = v[7];
    s.state.a_x = v[8];
    s.state.a_z = v[9];
    s.state.yaw_accel = v[10];
    out.push_back(s);
  }
  return out;
}

std::optional<std::vector<double>> read_plan_stamps(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  static const char* const kFields[] = {"timestamp"};
  std::vector<double> out;
  for (const StampedRow& r : read_stamped_table(file, kFields)) out.push_back(r.values[0]);
  return out;
}

DepthCamera sensor_image_camera(const DepthCamera& camera) {
  const double k = camera.downsample();
  Intrinsics in = camera.intrinsics();
  in.width = camera.cols();
  in.height = camera.rows();
  in.fx /= k;
  in.fy /= k;
  in.cx /= k;
  in.cy /= k;
  return DepthCamera(in, camera.min_range(), camera.max_range(), 1);
}

DepthImage sensor_image(const DepthCamera& camera, const DepthImage& full) {
  const int k = camera.downsample();
  DepthImage out{camera.cols(), camera.rows(), {}};
  out.depth.reserve(static_cast<size_t>(out.width) * out.height);
  for (int v = 0; v < out.height; ++v)
    for (int u = 0; u < out.width; ++u) out.depth.push_back(full.at(u * k, v * k));
  return out;
}

double recording_depth_scale(double max_range) {
  constexpr double kTum = 0.0002;  // 5000 units per metre: 13.1 m in 16 bits
  return max_range <= 65000.0 * kTum ? kTum : max_range / 65000.0;
}

namespace {

SequenceCamera recording_camera(const DepthCamera& camera) {
  return {camera.intrinsics(), recording_depth_scale(camera.max_range())};
}

}  // namespace

TrialRecorder::TrialRecorder(const fs::path& dir, const ExplorerConfig& engine, const std::string& objective)
    : dir_(dir),
      engine_(engine),
      objective_(objective),
      human_cam_(sensor_image_camera(engine.map.human.camera)),
      robot_cam_(sensor_image_camera(engine.map.robot.camera)) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !(fs::is_directory(dir_, ec) && fs::is_empty(dir_, ec))) {
    throw std::invalid_argument(
        fmt::format("{}: exists and is not an empty folder (a recording needs a new one)", dir_.string()));
  }
  fs::create_directories(fs::absolute(dir_).parent_path());
  staging_ = temporary_path_for(fs::absolute(dir_));
  fs::create_directory(staging_);
  try {
    human_ = std::make_unique<SequenceWriter>(staging_ / "human", recording_camera(human_cam_));
    robot_ = std::make_unique<SequenceWriter>(staging_ / "robot", recording_camera(robot_cam_));
  } catch (...) {
    fs::remove_all(staging_, ec);  // no destructor runs for a constructor that throws
    throw;
  }
  states_ = "# t x y z yaw v_x v_z yaw_rate a_x a_z yaw_accel (the robot's state at each mapping step: replay plans from it)\n";
  plans_ = "# t (the times the trial planned at: replay plans at exactly these)\n";
}

TrialRecorder::~TrialRecorder() {
  if (finished_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);  // the hidden folder this recorder made, nothing else
}

namespace {

// Writes one frame and reads it back as a replay will.
RecordedFrame record(SequenceWriter& writer, const StampedPose& pose, double t, const DepthCamera& camera,
                     const DepthCamera& image_camera, const DepthImage& full) {
  const fs::path png = writer.add_depth(t, sensor_image(camera, full));
  return {pose.isometry(), read_depth_png(png, writer.camera().depth_scale), &image_camera};
}

}  // namespace

RecordedFrame TrialRecorder::human_view(double t, const Eigen::Isometry3d& pose, const DepthImage& full) {
  const StampedPose p = human_->add_pose(t, pose);
  return record(*human_, p, t, engine_.map.human.camera, human_cam_, full);
}

void TrialRecorder::robot_state(double t, const RobotState& s) {
  robot_pose_ = robot_->add_pose(t, camera_pose_from_yaw(s.position, s.yaw));
  robot_t_ = t;
  states_ += fmt::format("{} {} {} {} {} {} {} {} {} {} {}\n", t,
                         s.position.x(), s.position.y(), s.position.z(), s.yaw, s.v_x, s.v_z, s.yaw_rate, s.a_x, s.a_z,
                         s.yaw_accel);
}

void TrialRecorder::plan(double t) { plans_ += fmt::format("{}\n", t); }

RecordedFrame TrialRecorder::robot_frame(const DepthImage& full) {
  return record(*robot_, robot_pose_, robot_t_, engine_.map.robot.camera, robot_cam_, full);
}

void TrialRecorder::finish() {
  human_->finish();
  robot_->finish();
  write_file_atomic(staging_ / "robot" / kStateFileName, states_);
  write_file_atomic(staging_ / "robot" / kPlanFileName, plans_);
  // The replay's engine reads the images as they are (downsample 1); the
  // objective keeps the configured camera's field of view.
  ExplorerConfig replay = engine_;
  for (SensorConfig* s : {static_cast<SensorConfig*>(&replay.map.robot), static_cast<SensorConfig*>(&replay.map.human)}) {
    s->camera = DepthCamera(s->camera.intrinsics(), s->camera.min_range(), s->camera.max_range(), 1);
  }
  write_file_atomic(staging_ / "config.yaml",
                    fmt::format("# A recorded trial. Replay it with\n"
                                "#   coexplore replay --config config.yaml --human human --robot robot --out OUT\n"
                                "{}replay:\n  objective: {}\n",
                                explorer_config_yaml(replay), objective_));
  std::error_code ec;
  if (fs::exists(dir_, ec)) fs::remove(dir_);  // the empty folder checked at the start
  fs::rename(staging_, dir_);
  finished_ = true;
}

}  // namespace coexplore
