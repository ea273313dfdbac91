#pragma once
// Poses in YAML: position + unit quaternion, world-from-sensor.
//
//   position: [x, y, z]
//   orientation: [qw, qx, qy, qz]        # or {w: .., x: .., y: .., z: ..}
//   frame: camera                          # optional: camera (default) or body
//
// With frame: body the pose is that of a body (x forward, z up) carrying a
// forward-looking camera, and the camera pose is body * body_R_camera().

#include <Eigen/Geometry>
#include <filesystem>
#include <yaml-cpp/yaml.h>

#include "coexplore/base/config_file.h"

namespace coexplore {

/// Parses a pose map. The quaternion is normalised; a zero-norm or non-finite
/// quaternion, a missing key or a malformed value throws a ConfigError naming it.
Eigen::Isometry3d parse_pose(const ConfigSection& section);

/// Reads a pose file (a pose map at the top level).
Eigen::Isometry3d read_pose_file(const std::filesystem::path& path);

/// The pose map of a world-from-camera pose (frame: camera), for writers.
YAML::Node pose_to_yaml(const Eigen::Isometry3d& world_from_camera);

}  // namespace coexplore
