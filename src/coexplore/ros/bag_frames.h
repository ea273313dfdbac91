#pragma once
// Reading recorded ROS 1 bags directly, with no master: the depth frames of a
// human and a robot camera (Image + CameraInfo pairs) with their poses from
// the bag's /tf and /tf_static, as engine-ready DepthFrames. A replay driver
// feeds them to the engine (add_human_view / add_robot_frame).

#include <filesystem>
#include <functional>
#include <string>

#include "coexplore/io/config.h"
#include "coexplore/ros/live_explorer.h"

namespace coexplore::ros1 {

/// Which topics and frames of a bag to read.
struct BagTopics {
  /// Image topics; each camera's CameraInfo is the sibling topic camera_info
  /// (/robot/depth -> /robot/camera_info). A leading '/' is implied.
  std::string human = "/human/depth";
  std::string robot = "/robot/depth";
  std::string world_frame = "map";
  double depth_scale = 0.001;  ///< metres per unit of a 16UC1 image
};

/// What a bag held.
struct BagReport {
  int64_t human = 0, robot = 0;  ///< frames handed to the visitor
  int64_t dropped_no_pose = 0;   ///< no transform world <- camera at the image's stamp
  int64_t unmatched = 0;         ///< an image or camera info without its partner (same stamp)
  int64_t bad = 0;               ///< messages that could not be converted
};

/// The sibling camera_info topic of an image topic, with a leading '/'.
std::string camera_info_topic(const std::string& image_topic);

/// Calls visit(stream, frame) for every human and robot frame of `bag`, in the
/// bag's order; each camera model takes its size and K from the camera info
/// and its ranges and downsampling from `sensors`. Frames whose pose is not in
/// the bag's transforms are counted and skipped, never guessed. Throws
/// std::runtime_error naming the file when it is not a readable bag, and
/// whatever `visit` throws.
BagReport for_each_bag_frame(const std::filesystem::path& bag, const BagTopics& topics, const MapConfig& sensors,
                             const std::function<void(LiveStream, const DepthFrame&)>& visit);

}  // namespace coexplore::ros1
