#pragma once
// Recorded depth sequences in the layout of the TUM RGB-D benchmark. A
// sequence is a folder holding
//
//   depth.txt        "timestamp filename" per line; '#' starts a comment
//   depth/*.png      16-bit depth images, 0 = no return
//   groundtruth.txt  "timestamp tx ty tz qx qy qz qw" per line: the camera's
//                    optical centre in the world (z forward, x right, y down)
//   camera.yaml      width, height, fx, fy, cx, cy, depth_scale (metres per
//                    unit: TUM's 5000 per metre is 0.0002)
//
// Pixel (u, v), counted from 0, at depth Z is the camera-frame point
// ((u - cx) Z / fx, (v - cy) Z / fy, Z) (DepthCamera::back_project). A depth
// frame's pose is the pose stream interpolated at its stamp (PoseStream::at).

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "coexplore/io/pose_stream.h"
#include "coexplore/sensor/depth_camera.h"

namespace coexplore {

class ConfigFile;

/// camera.yaml: the intrinsics of the images and their depth unit.
struct SequenceCamera {
  Intrinsics intrinsics;
  double depth_scale = 0.0002;  ///< metres per unit

  /// Throws std::invalid_argument naming the bad value: intrinsics that
  /// check_intrinsics refuses, a depth_scale outside (0, 1].
  void validate() const;
};

/// Reads camera.yaml (strict keys, every key required); errors name the file and key.
SequenceCamera read_sequence_camera(const std::filesystem::path& file);
/// camera.yaml's keys from a file already parsed (read_sequence_camera's rules).
SequenceCamera parse_sequence_camera(const ConfigFile& file);
/// camera.yaml's text, each number the shortest that reads back exactly (a reader gets `camera` back).
std::string sequence_camera_yaml(const SequenceCamera& camera);

/// One line of depth.txt.
struct DepthEntry {
  double t = 0.0;
  std::filesystem::path file;  ///< resolved against the sequence folder
  int line = 0;                ///< 1-based line in depth.txt, for messages
};

/// A sequence whose text files have been read and checked; images are read
/// on demand. Stamps strictly increase in both files.
struct Sequence {
  std::filesystem::path dir;
  SequenceCamera camera;
  std::vector<DepthEntry> frames;
  PoseStream poses;

  /// The frame's image in metres. Throws std::runtime_error naming the file
  /// for an unreadable image or one whose size is not camera.yaml's.
  DepthImage read_depth(const DepthEntry& frame) const;
};

/// Reads and checks a sequence folder: every file present, every line well
/// formed (numbers finite, stamps strictly increasing with finite
/// differences, quaternions unit to 1%), every image depth.txt names a
/// regular file under the folder (a relative name). Throws std::runtime_error
/// "FILE:LINE: problem" on the first fault.
Sequence read_sequence(const std::filesystem::path& dir);

/// One line of a table of stamped numbers.
struct StampedRow {
  int line = 0;                ///< 1-based
  std::vector<double> values;  ///< values[0] is the time stamp
};

/// The rows of a text table such as groundtruth.txt: '#' starts a comment,
/// blank lines are skipped, every other line holds exactly fields.size()
/// finite numbers (`fields` names them in messages) and its first, the time
/// stamp, is later than the line before's. Throws std::runtime_error
/// "FILE:LINE: problem" on the first fault.
std::vector<StampedRow> read_stamped_table(const std::filesystem::path& file, std::span<const char* const> fields);
/// read_stamped_table on the text of `file` (named in messages), already read.
std::vector<StampedRow> parse_stamped_table(std::string_view text, const std::filesystem::path& file,
                                            std::span<const char* const> fields);
/// groundtruth.txt's poses from its text (read_sequence's rules; `file` names it).
PoseStream parse_groundtruth(std::string_view text, const std::filesystem::path& file);
/// depth.txt's entries from its text (read_sequence's rules), the images
/// resolved against `dir`; `file` names it in messages.
std::vector<DepthEntry> parse_depth_list(std::string_view text, const std::filesystem::path& file,
                                         const std::filesystem::path& dir);

/// depth / scale rounded to the nearest unit, 0 for no return (0 or not finite).
/// Throws std::invalid_argument for a depth beyond 65535 units.
uint16_t depth_units(float depth, double depth_scale);

/// Writes a sequence frame by frame. Images go to dir/depth/ as they come;
/// finish() writes camera.yaml, depth.txt and groundtruth.txt. Numbers are
/// written at full precision, so that a reader gets every stamp and pose the
/// writer returned bit for bit.
class SequenceWriter {
 public:
  /// Creates dir and dir/depth. Throws std::invalid_argument for a bad camera.
  SequenceWriter(std::filesystem::path dir, const SequenceCamera& camera);

  const SequenceCamera& camera() const { return camera_; }
  /// Adds a pose sample (stamps strictly increasing) and returns it as a
  /// reader of the finished sequence will see it.
  StampedPose add_pose(double t, const Eigen::Isometry3d& world_from_camera);
  /// Quantises `depth` (metres, camera.yaml's size) with depth_units, writes
  /// it as the next PNG and lists it at t; returns the PNG's path.
  std::filesystem::path add_depth(double t, const DepthImage& depth);
  /// Writes the text files.
  void finish() const;

 private:
  std::filesystem::path dir_;
  SequenceCamera camera_;
  std::string depth_txt_, groundtruth_txt_;
  std::vector<StampedPose> poses_;
  int frames_ = 0;
  double last_depth_t_ = 0.0;
};

}  // namespace coexplore
