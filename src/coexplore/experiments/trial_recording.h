#pragma once
// `coexplore trial --record DIR`: the trial's frames as two sequences in the
// TUM layout (io/sequence.h), DIR/human and DIR/robot, plus what replaying
// them needs to reproduce the trial exactly:
//
//   DIR/config.yaml      the engine's config and the objective (replay section)
//   DIR/robot/state.txt  "t x y z yaw v_x v_z yaw_rate a_x a_z yaw_accel" per
//                        mapping step: the state the trial planned from
//   DIR/robot/plans.txt  "t" per plan: the times the trial planned at
//
// The images are those the sensors deliver: every downsample-th pixel of the
// camera, as an image of the used size with the intrinsics scaled to it, in
// 16-bit units of depth_scale. While recording, the trial fuses exactly these
// images (read back from disk) at exactly the poses a reader gets, so a replay
// rebuilds its map cell for cell. The recorded trial is therefore its own run,
// not the unrecorded trial of the same seed: the depths are quantised (0.2 mm
// steps) and the engine back-projects images in double instead of taking the
// simulator's float world points, so a few points fall into neighbouring
// cells and the runs part after a while.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coexplore/engine/explorer_config.h"
#include "coexplore/io/sequence.h"
#include "coexplore/planning/robot_state.h"
#include "coexplore/sensor/depth_camera.h"

namespace coexplore {

/// One robot state sample of state.txt.
struct StampedState {
  double t = 0.0;
  RobotState state;
};

/// The optional file of a robot sequence holding the recorded robot states.
inline constexpr const char* kStateFileName = "state.txt";
/// Reads state.txt (FILE:LINE errors as io's tables); nullopt when there is none.
std::optional<std::vector<StampedState>> read_robot_states(const std::filesystem::path& file);
/// The optional file of a robot sequence listing the times the trial planned at.
inline constexpr const char* kPlanFileName = "plans.txt";
/// Reads plans.txt (one stamp per line, strictly increasing; FILE:LINE
/// errors as io's tables); nullopt when there is none.
std::optional<std::vector<double>> read_plan_stamps(const std::filesystem::path& file);

/// The camera whose images are `camera`'s every downsample-th pixel: the used
/// size, intrinsics divided by the factor, no further downsampling.
DepthCamera sensor_image_camera(const DepthCamera& camera);
/// The used pixels of a full-size image of `camera`, as sensor_image_camera's image.
DepthImage sensor_image(const DepthCamera& camera, const DepthImage& full);
/// The depth unit a recording stores a sensor of `max_range` metres with:
/// TUM's 0.0002 m when 16 bits hold the range, else range / 65000.
double recording_depth_scale(double max_range);

/// A frame as the trial fuses it while recording: what a replay will read.
struct RecordedFrame {
  Eigen::Isometry3d pose;
  DepthImage depth;
  const DepthCamera* camera;  ///< the recording's camera of that sensor
};

/// Writes a recording into a hidden staging folder beside DIR and renames it
/// to DIR in finish(); destroyed unfinished, it removes the staging folder.
class TrialRecorder {
 public:
  /// `engine` is the trial's engine config, `objective` its objective.
  /// Throws std::invalid_argument when DIR exists and is not an empty folder.
  TrialRecorder(const std::filesystem::path& dir, const ExplorerConfig& engine, const std::string& objective);
  ~TrialRecorder();
  TrialRecorder(const TrialRecorder&) = delete;
  TrialRecorder& operator=(const TrialRecorder&) = delete;

  /// A human view at t from the human camera's full-size image.
  RecordedFrame human_view(double t, const Eigen::Isometry3d& pose, const DepthImage& full);
  /// The robot's state at t (a pose sample and a state line).
  void robot_state(double t, const RobotState& state);
  /// A robot frame at the last robot_state's time, from a full-size image.
  RecordedFrame robot_frame(const DepthImage& full);
  /// A plan made at t (a line of plans.txt).
  void plan(double t);
  /// Writes the text files and config.yaml and renames the folder to DIR.
  void finish();

 private:
  std::filesystem::path dir_, staging_;
  ExplorerConfig engine_;
  std::string objective_;
  DepthCamera human_cam_, robot_cam_;  // the sensors' image cameras
  std::unique_ptr<SequenceWriter> human_, robot_;
  std::string states_, plans_;
  double robot_t_ = 0.0;
  StampedPose robot_pose_;
  bool finished_ = false;
};

}  // namespace coexplore
