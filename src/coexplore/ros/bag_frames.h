#pragma once
// Reading recorded ROS 1 bags directly, with no master: the depth frames of a
// human and a robot camera (Image + CameraInfo pairs) with their poses from
// the bag's /tf and /tf_static, as engine-ready DepthFrames. BagFrames indexes
// a bag (stamp, pose and camera of every frame) and reads each image when it
// is asked for, so that a replay holds one image at a time whatever the bag's
// size; `coexplore replay --bag` (bag_replay.h) drives the engine with it.
// No ROS type appears in this header.

#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "coexplore/io/config.h"
#include "coexplore/ros/live_explorer.h"

namespace coexplore::ros1 {

/// `topic` with a leading '/': a bag stores its topics rooted, a user may leave it out.
std::string rooted_topic(const std::string& topic);

/// Which topics and frames of a bag to read.
struct BagTopics {
  /// Image topics; each camera's CameraInfo is the sibling topic camera_info
  /// (/robot/depth -> /robot/camera_info). A leading '/' is implied.
  std::string human = "/human/depth";
  std::string robot = "/robot/depth";
  std::string world_frame = "map";
  double depth_scale = 0.001;  ///< metres per unit of a 16UC1 image
};

/// What a bag held, in all and for each stream.
struct BagReport {
  /// One stream's counts.
  struct Stream {
    int64_t frames = 0;           ///< paired frames with a pose
    int64_t dropped_no_pose = 0;  ///< no transform world <- camera at the image's stamp
    int64_t unmatched = 0;        ///< an image or camera info without its partner (same stamp)
    int64_t bad = 0;              ///< image / camera info pairs that could not be converted
  };
  int64_t human = 0, robot = 0;  ///< frames with a pose
  int64_t dropped_no_pose = 0;   ///< no transform world <- camera at the image's stamp
  int64_t unmatched = 0;         ///< an image or camera info without its partner (same stamp)
  int64_t bad = 0;               ///< messages that could not be converted (tf ones included)
  Stream human_stream, robot_stream;
};

/// The sibling camera_info topic of an image topic, with a leading '/'.
std::string camera_info_topic(const std::string& image_topic);

/// A bag's paired frames: read once for their stamps, poses and cameras; each
/// image read again when load() asks for it.
class BagFrames {
 public:
  /// One frame of the index.
  struct Entry {
    LiveStream stream = LiveStream::kRobot;
    double t = 0.0;
    /// World-from-camera from the bag's transforms: translation and the
    /// transform's quaternion (normalised), which isometry() turns into the
    /// same matrix as the conversions' isometry().
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    DepthCamera camera;  ///< from its camera info and the configured sensor
    int64_t number = 0;  ///< 1-based among its stream's image messages, for messages
  };

  /// Indexes `bag`: first every /tf and /tf_static into one tf2 cache spanning
  /// the bag, then the image / camera-info pairs by stamp in the bag's order;
  /// frames without a pose are counted and skipped, never guessed. Each
  /// camera takes its size and K from the camera info and its ranges and
  /// downsampling from `sensors`. Throws std::runtime_error naming the file
  /// when it is not a readable bag.
  BagFrames(const std::filesystem::path& bag, const BagTopics& topics, const MapConfig& sensors);
  ~BagFrames();
  BagFrames(const BagFrames&) = delete;
  BagFrames& operator=(const BagFrames&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// The frames in the bag's order.
  const std::vector<Entry>& frames() const { return frames_; }
  const BagReport& report() const { return report_; }
  /// The bag's topics with their message types, sorted by topic.
  std::vector<std::pair<std::string, std::string>> topics() const;
  /// The frame of entry `i` with its image. Throws std::runtime_error naming
  /// the bag for an image that no longer reads (a bag changed meanwhile).
  DepthFrame load(size_t i) const;

 private:
  struct Bag;  // the open bag and where each frame's messages are
  std::filesystem::path path_;
  BagTopics topics_;
  std::unique_ptr<Bag> bag_;
  std::vector<Entry> frames_;
  BagReport report_;
};

/// Calls visit(stream, frame) for every human and robot frame of `bag`, in the
/// bag's order (BagFrames, each frame loaded in turn). Throws what BagFrames
/// and `visit` throw.
BagReport for_each_bag_frame(const std::filesystem::path& bag, const BagTopics& topics, const MapConfig& sensors,
                             const std::function<void(LiveStream, const DepthFrame&)>& visit);

}  // namespace coexplore::ros1
