#pragma once
// An independent test of RoiFrustum::contains for the tests: the region as
// the intersection of the pyramid's half-spaces (or the wedge's half-planes)
// rather than as the union of two tetrahedra (triangles). Test-only.

#include <Eigen/Geometry>

#include "coexplore/map/roi_frustum.h"

namespace coexplore::testing {

inline bool contains_by_halfspaces(const RoiFrustum& f, const Eigen::Vector3d& p) {
  constexpr double kEps = 1e-9;  // the same relative boundary tolerance as RoiFrustum
  const auto& v = f.vertices();
  if (f.planar()) {
    // The wedge apex, left and right far points is convex: three half-planes.
    const Eigen::Vector2d a = v[0].head<2>(), l = v[1].head<2>(), r = v[2].head<2>(), q = p.head<2>();
    auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& w) { return u.x() * w.y() - u.y() * w.x(); };
    const double area = cross(l - a, r - a);
    const double sgn = area > 0 ? 1 : -1, tol = kEps * std::fabs(area);
    return cross(l - a, q - a) * sgn >= -tol && cross(r - l, q - l) * sgn >= -tol && cross(a - r, q - r) * sgn >= -tol;
  }
  // Four side planes through the apex and the far plane; the centroid is inside.
  const Eigen::Vector3d centroid = (v[0] + v[1] + v[2] + v[3] + v[4]) / 5.0;
  auto same_side = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double ref = n.dot(centroid - a);
    const double tol = kEps * n.norm() * (v[1] - v[0]).norm();
    return n.dot(p - a) * (ref > 0 ? 1 : -1) >= -tol;
  };
  return same_side(v[0], v[1], v[2]) && same_side(v[0], v[2], v[3]) && same_side(v[0], v[3], v[4]) &&
         same_side(v[0], v[4], v[1]) && same_side(v[1], v[2], v[3]);
}

}  // namespace coexplore::testing
