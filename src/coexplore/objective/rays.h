#pragma once
// The rays a candidate viewpoint casts, and the cells one ray traverses.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "coexplore/map/grid_geometry.h"
#include "coexplore/map/voxel_traversal.h"

namespace coexplore {

/// Unit ray directions of a viewpoint. Camera-frame directions turn with the
/// viewpoint's orientation; world-frame ones (the planar fan) do not.
struct RayPattern {
  std::vector<Eigen::Vector3d> directions;
  bool world_frame = false;
};

/// A grid of rays filling a pinhole field of view (camera frame, z forward):
/// ceil(hfov / spacing) x ceil(vfov / spacing) rays at the centres of equal
/// angular steps, direction (tan a, tan b, 1) normalised. Throws
/// std::invalid_argument for a field of view outside (0, pi) or a non-positive spacing.
RayPattern camera_ray_pattern(double hfov, double vfov, double spacing);

/// An omnidirectional fan of `beams` rays in the world xy-plane at angles
/// 2 pi (k + 1/2) / beams (the half step keeps rays off the diagonals through
/// cell corners). Throws std::invalid_argument for beams < 1.
RayPattern planar_fan_pattern(int beams);

/// One traversed cell of a ray: linear index and distance mu from the sensor
/// (metres, at the midpoint of the ray's entry and exit of the cell).
struct RayCell {
  int64_t index;
  double mu;
};

/// Appends to `out` the cells the ray origin + t * dir (|dir| = 1, t in
/// [0, max_range]) traverses, in order, stopping at the map boundary. The cell
/// holding the origin is left out: the sensor sits in it, and counting it on
/// every ray would weigh it once per ray. `origin` must be inside the grid.
inline void cast_ray(const GridGeometry& g, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                     double max_range, std::vector<RayCell>& out) {
  bool first = true;
  traverse_segment(g, origin, origin + dir * max_range,
                   [&](const CellIndex&, int64_t idx, double t_enter, double t_exit) {
                     if (first) {
                       first = false;
                       return true;
                     }
                     out.push_back({idx, 0.5 * (t_enter + t_exit) * max_range});
                     return true;
                   });
}

}  // namespace coexplore
