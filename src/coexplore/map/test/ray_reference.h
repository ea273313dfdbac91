#pragma once
// The plain ray cast the fast RayCaster is checked against: the clipped
// traverse_segment with mu at each cell's entry-exit midpoint. Test-only.

#include <Eigen/Core>
#include <vector>

#include "coexplore/map/ray_caster.h"
#include "coexplore/map/voxel_traversal.h"

namespace coexplore::testing {

/// Appends to `out` the cells the ray origin + t * dir (|dir| = 1, t in
/// [0, max_range]) traverses, in order, stopping at the map boundary, leaving
/// out the origin's cell (the sensor sits in it).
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


}  // namespace coexplore::testing
