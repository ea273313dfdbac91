#pragma once
// The rays a candidate viewpoint casts (its beams, METHOD.md §4.1). The cells
// each ray traverses come from map/ray_caster.h.

#include <Eigen/Core>
#include <vector>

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

}  // namespace coexplore
