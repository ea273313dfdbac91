#include "coexplore/map/roi_frustum.h"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace coexplore {
namespace {

// Relative tolerance for boundary-inclusive tests.
constexpr double kEps = 1e-9;

double orient3(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
               const Eigen::Vector3d& d) {
  return (b - a).cross(c - a).dot(d - a);
}

bool in_tetrahedron(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                    const Eigen::Vector3d& d, const Eigen::Vector3d& p) {
  const double vol = orient3(a, b, c, d);
  const double tol = kEps * std::fabs(vol);
  // p is inside when replacing any vertex by p keeps the orientation's sign.
  const double s0 = orient3(p, b, c, d) * (vol > 0 ? 1 : -1);
  const double s1 = orient3(a, p, c, d) * (vol > 0 ? 1 : -1);
  const double s2 = orient3(a, b, p, d) * (vol > 0 ? 1 : -1);
  const double s3 = orient3(a, b, c, p) * (vol > 0 ? 1 : -1);
  return s0 >= -tol && s1 >= -tol && s2 >= -tol && s3 >= -tol;
}

double orient2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, w = c - a;
  return u.x() * w.y() - u.y() * w.x();
}

bool in_triangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                 const Eigen::Vector2d& p) {
  const double area = orient2(a, b, c);
  const double sgn = area > 0 ? 1 : -1;
  const double tol = kEps * std::fabs(area);
  return orient2(p, b, c) * sgn >= -tol && orient2(a, p, c) * sgn >= -tol &&
         orient2(a, b, p) * sgn >= -tol;
}

}  // namespace

RoiFrustum::RoiFrustum(const DepthCamera& camera, const Eigen::Isometry3d& world_from_camera,
                       double range, double p, bool planar)
    : planar_(planar) {
  if (!(p > 0.0 && p <= 1.0)) {
    throw std::invalid_argument(fmt::format("human FoV fraction must be in (0, 1], got {}", p));
  }
  if (!(range > 0.0 && std::isfinite(range))) {
    throw std::invalid_argument(fmt::format("human range must be positive, got {}", range));
  }
  const Intrinsics& k = camera.intrinsics();
  // The central window in continuous image coordinates (pixel centres at integers).
  const double w = k.width, h = k.height;
  const double u0 = 0.5 * w * (1.0 - p) - 0.5, u1 = 0.5 * w * (1.0 + p) - 0.5;
  const double v0 = 0.5 * h * (1.0 - p) - 0.5, v1 = 0.5 * h * (1.0 + p) - 0.5;
  v_[0] = world_from_camera.translation();
  if (!planar) {
    v_[1] = world_from_camera * camera.back_project(u0, v0, range);
    v_[2] = world_from_camera * camera.back_project(u1, v0, range);
    v_[3] = world_from_camera * camera.back_project(u1, v1, range);
    v_[4] = world_from_camera * camera.back_project(u0, v1, range);
  } else {
    // The optical axis row, flattened onto the horizontal plane of the apex.
    auto flat = [&](double u) {
      Eigen::Vector3d q = world_from_camera * camera.back_project(u, k.cy, range);
      q.z() = v_[0].z();
      return q;
    };
    v_[1] = flat(u0);
    v_[2] = flat(u1);
    v_[3] = flat(k.cx);
    v_[4] = v_[3];
  }
}

bool RoiFrustum::contains(const Eigen::Vector3d& p) const {
  if (planar_) {
    const Eigen::Vector2d a = v_[0].head<2>(), l = v_[1].head<2>(), r = v_[2].head<2>(),
                          c = v_[3].head<2>(), q = p.head<2>();
    return in_triangle(a, l, c, q) || in_triangle(a, c, r, q);
  }
  return in_tetrahedron(v_[0], v_[1], v_[2], v_[3], p) || in_tetrahedron(v_[0], v_[1], v_[3], v_[4], p);
}

double RoiFrustum::measure() const {
  if (planar_) {
    return 0.5 * std::fabs(orient2(v_[0].head<2>(), v_[1].head<2>(), v_[2].head<2>()));
  }
  return (std::fabs(orient3(v_[0], v_[1], v_[2], v_[3])) + std::fabs(orient3(v_[0], v_[1], v_[3], v_[4]))) / 6.0;
}

Eigen::AlignedBox3d RoiFrustum::bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto& v : v_) b.extend(v);
  return b;
}

int64_t mark_roi(OccupancyGrid& grid, const RoiFrustum& frustum) {
  const GridGeometry& g = grid.geometry();
  const Eigen::AlignedBox3d b = frustum.bounds();
  CellIndex lo = g.cell_of(b.min()), hi = g.cell_of(b.max());
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(lo[a], 0);
    hi[a] = std::min(hi[a], g.dims()[a] - 1);
  }
  if (frustum.planar()) {  // a 2D wedge marks every layer's cells by their xy
    lo.z() = 0;
    hi.z() = g.dims().z() - 1;
  }
  int64_t marked = 0;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const CellIndex c(x, y, z);
        const int64_t i = g.linear(c);
        if (!grid.roi(i) && frustum.contains(g.center(c))) {
          grid.set_roi(i, true);
          ++marked;
        }
      }
    }
  }
  return marked;
}

}  // namespace coexplore
