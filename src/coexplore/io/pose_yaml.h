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
#include <string_view>
#include <yaml-cpp/yaml.h>

namespace coexplore {

/// Parses a pose map; `section` names it in messages. The quaternion is
/// normalised; a zero-norm or non-finite quaternion, a missing key or a
/// malformed value throws std::invalid_argument naming it.
Eigen::Isometry3d parse_pose(const YAML::Node& node, std::string_view section);

/// Reads a pose file (a pose map at the top level); errors name the file.
Eigen::Isometry3d read_pose_file(const std::filesystem::path& path);

/// The pose map of a world-from-camera pose (frame: camera), for writers.
YAML::Node pose_to_yaml(const Eigen::Isometry3d& world_from_camera);

}  // namespace coexplore
