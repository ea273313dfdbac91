#pragma once
// An observation file: one sensor's pose and what it saw (a point cloud or a
// 16-bit depth image). Relative paths are resolved against the file's folder.
//
//   sensor: human                      # human or robot (the config section)
//   pose: {position: [..], orientation: [..], frame: body}   # or a pose file
//   cloud: scan.ply                    # .ply or .pcd, points in the sensor frame
//   cloud_frame: sensor                # or world
//   # or instead of cloud:
//   depth: depth.png                   # 16-bit PNG, the sensor's intrinsics
//   depth_scale: 0.001                 # metres per unit

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "coexplore/io/config.h"

namespace coexplore {

struct ObservationSpec {
  std::filesystem::path file;  ///< the observation YAML itself
  std::string sensor;          ///< "human", "robot" or "" (not given)
  Eigen::Isometry3d world_from_sensor = Eigen::Isometry3d::Identity();
  std::filesystem::path cloud;  ///< absolute or cwd-relative; empty if a depth image
  bool cloud_in_world = false;
  std::filesystem::path depth;  ///< empty if a cloud
  double depth_scale = 0.001;
};

/// Reads an observation YAML (strict keys); errors name the file and key.
ObservationSpec read_observation_file(const std::filesystem::path& path);

class ConfigFile;
/// read_observation_file on a config already loaded (paths resolved against file.folder()).
ObservationSpec parse_observation(const ConfigFile& file);

/// An observation as world-frame points ready for ScanIntegrator::integrate.
struct ObservationScan {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3f> points;  ///< world frame; NaN/inf kept for the integrator to count
  int64_t nonfinite = 0;                ///< NaN/inf points among them
  int64_t below_min_range = 0;          ///< finite cloud points closer than min_range, dropped
};

/// Loads the cloud or depth image of `spec` and expresses it in the world frame.
/// A depth image must match the sensor's image size; it is downsampled and its
/// zero pixels follow the sensor's no-return policy. A cloud is used as it is
/// (no downsampling: its points have no pixel grid), minus points closer than
/// min_range. Reader errors name the data file.
ObservationScan load_observation_scan(const ObservationSpec& spec, const SensorConfig& sensor);

}  // namespace coexplore
