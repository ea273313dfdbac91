#pragma once
// Brute-force mesh queries that the fast ones (RayScene's BVH) are tested against.

#include <Eigen/Core>
#include <algorithm>
#include <limits>

#include "coexplore/sim/triangle_mesh.h"

namespace coexplore::testing {

/// Euclidean distance from p to the closest triangle, by checking every
/// triangle: the brute-force reference for the BVH query.
inline double brute_force_distance(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d q =
        closest_point_on_triangle(p, mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(),
                                  mesh.vertices[t[2]].cast<double>());
    best = std::min(best, (q - p).norm());
  }
  return best;
}

}  // namespace coexplore::testing
