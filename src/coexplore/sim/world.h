#pragma once
// Ground-truth worlds: a triangle mesh, the map box, the human's pose and the
// robot's start region. Built-in: the paper's four simulation environments and
// its hardware arena; any Assimp-readable mesh can be one through a YAML file.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "coexplore/sim/triangle_mesh.h"

namespace coexplore {

/// One environment of a trial.
struct World {
  std::string name;
  std::string description;
  TriangleMesh mesh;
  Eigen::AlignedBox3d box;      ///< the map box (min, max)
  double resolution = 0.3;      ///< suggested grid resolution
  /// The human's head camera, world-from-camera (camera z forward, y down).
  Eigen::Isometry3d human_pose = Eigen::Isometry3d::Identity();
  /// Where the robot may start: 4 x 4 m around the human (clipped to the box
  /// shrunk by 0.5 m), flat at z = start_height.
  Eigen::AlignedBox3d robot_start_box;
  double start_height = 0.0;    ///< the human's camera height
  double human_range = 10.0;    ///< suggested human sensor range (Table I)
  double human_fov_fraction = 0.4;  ///< suggested central FoV fraction (Table I)

  Eigen::Vector3d human_position() const { return human_pose.translation(); }
  /// Heading of the human's optical axis about world z (rad).
  double human_yaw() const;
  /// Throws std::invalid_argument naming the problem: empty mesh, empty box,
  /// human outside the box, non-positive resolution.
  void validate() const;
};

/// The built-in environment names, in a fixed order.
const std::vector<std::string>& builtin_world_names();

/// A built-in world by name: single_wall, two_walls, multiple_obstacles (rooms
/// filling the map box), room_small_single_wall, room_small_two_walls,
/// room_small_multiple_obstacles (the same obstacles in a 16 x 20 x 5 m room),
/// cave, arena; "cave:SEED" generates the cave with another seed. Throws
/// std::invalid_argument for an unknown name.
World make_builtin_world(const std::string& name);

/// The cave generated from `seed` (the built-in "cave" uses seed 1).
World make_cave_world(uint64_t seed);

/// Reads a world from YAML (strict keys; the mesh path is relative to the YAML):
///
///     name: my_room                  # optional, default: the file's stem
///     mesh: room.obj                 # any format Assimp reads
///     mesh_scale: 1.0                # optional
///     box: {min: [0, 0, 0], max: [30, 30, 10]}
///     resolution: 0.3                # optional
///     human:
///       position: [15, 5, 1.7]
///       yaw: 1.5708                  # heading about z (rad), or
///       # quaternion: [w, x, y, z]   # body orientation (x forward, z up)
///     human_range: 10                # optional
///     human_fov_fraction: 0.4        # optional
///
/// Throws std::invalid_argument "FILE:LINE: key: problem" (a ConfigError), the
/// mesh's own errors under the key `mesh`, a grid too large for memory under
/// `resolution` (or `box`).
World load_world_yaml(const std::string& path);

class ConfigFile;
/// load_world_yaml on a config already loaded (the mesh path is resolved
/// against file.folder(); the name defaults to the file's stem).
World parse_world_config(const ConfigFile& file);

/// A world YAML's `name`, or the file's stem when it gives none.
std::string world_name_of(const ConfigFile& file);

/// Whether load_world takes `name` as a built-in world (a built-in name or cave:SEED).
bool is_builtin_world_name(const std::string& name);

/// A built-in name first, otherwise a YAML path. Unknown names -> std::invalid_argument.
World load_world(const std::string& name_or_yaml_path);

class RayScene;

/// A robot start position drawn uniformly from the world's start box with
/// std::mt19937_64(seed): the first draw whose sphere of `radius` is clear of
/// the mesh and which the human can see (a clear segment from the human, so it
/// is in free space, not inside an obstacle). Throws std::runtime_error if
/// none of `max_tries` draws qualifies.
Eigen::Vector3d sample_robot_start(const World& world, const RayScene& scene, double radius, uint64_t seed,
                                   int max_tries = 10000);

/// The robot start box for a human position: +-2 m in x and y, clipped to the
/// map box shrunk by 0.5 m, flat at the human's height.
Eigen::AlignedBox3d robot_start_box_around(const Eigen::Vector3d& human, const Eigen::AlignedBox3d& box);

}  // namespace coexplore
