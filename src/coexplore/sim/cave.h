#pragma once
// A procedurally generated cave: a signed-distance-like field (chambers and
// passages carved out of rock, a rock pillar, seeded fractal noise) meshed by
// marching tetrahedra into a closed, watertight surface.

#include <Eigen/Core>
#include <cstdint>
#include <functional>

#include "coexplore/sim/triangle_mesh.h"

namespace coexplore {

/// Meshes the zero level set of `field` over the box [min, max] sampled every
/// `spacing` metres: negative values are free space, the rest solid. Samples
/// on the sampling box's faces are forced solid, so the surface is closed; edge
/// vertices are shared, so it is watertight; faces are oriented towards free space.
TriangleMesh mesh_level_set(const std::function<double(const Eigen::Vector3d&)>& field,
                            const Eigen::Vector3d& min, const Eigen::Vector3d& max, double spacing);

/// Seeded 3D fractal value noise in about [-1, 1] (octaves at `wavelength`,
/// /2, /4, ...): deterministic for a given seed on every platform.
double fractal_noise(const Eigen::Vector3d& p, uint64_t seed, double wavelength, int octaves);

/// The cave's field (negative in free space) for a seed: chamber A around the
/// human, a passage past a rock pillar into the larger chamber B (the area of
/// interest), a second passage to chamber C and a side passage to chamber D.
double cave_field(const Eigen::Vector3d& p, uint64_t seed);

/// Floor height of the cave near the human (z of the flattened floor).
inline constexpr double kCaveFloorZ = 0.8;

}  // namespace coexplore
