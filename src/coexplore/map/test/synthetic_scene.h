#pragma once
// Seeded synthetic scenes (a floor, walls and boxes at 1 to 5 m) ray cast
// analytically from a camera pose, for the map tests and the map benchmark.
// Test/bench-only; the sim layer has the real scene ray caster.

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "coexplore/sensor/depth_camera.h"
#include "coexplore/sensor/frames.h"

namespace coexplore::testing {

/// Axis-aligned boxes; a plane is a thin box.
struct Scene {
  std::vector<Eigen::AlignedBox3d> boxes;

  /// Distance along the unit ray from o to the first box surface, or +inf.
  double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& dir) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& b : boxes) {
      double t0 = 0.0, t1 = best;
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a) {
        if (dir[a] == 0.0) {
          if (o[a] < b.min()[a] || o[a] > b.max()[a]) hit = false;
          continue;
        }
        double ta = (b.min()[a] - o[a]) / dir[a], tb = (b.max()[a] - o[a]) / dir[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) hit = false;
      }
      if (hit && t0 > 0.0 && t0 < best) best = t0;
    }
    return best;
  }
};

/// A room around `center`: floor, ceiling, four walls 1.5 to 5.5 m away and
/// `n_boxes` random boxes 1 to 5 m from the centre.
inline Scene random_scene(uint64_t seed, const Eigen::Vector3d& center, int n_boxes = 12) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  const double t = 0.05;
  auto wall = [&] { return 1.5 + 4.0 * u(rng); };
  const double xn = wall(), xp = wall(), yn = wall(), yp = wall();
  const double zf = center.z() - 0.8 - 0.5 * u(rng), zc = center.z() + 1.0 + 1.5 * u(rng);
  const Eigen::Vector3d c = center;
  s.boxes.emplace_back(Eigen::Vector3d(c.x() - xn - t, c.y() - yn, zf - t), Eigen::Vector3d(c.x() + xp + t, c.y() + yp, zf));
  s.boxes.emplace_back(Eigen::Vector3d(c.x() - xn - t, c.y() - yn, zc), Eigen::Vector3d(c.x() + xp + t, c.y() + yp, zc + t));
  s.boxes.emplace_back(Eigen::Vector3d(c.x() + xp, c.y() - yn, zf), Eigen::Vector3d(c.x() + xp + t, c.y() + yp, zc));
  s.boxes.emplace_back(Eigen::Vector3d(c.x() - xn - t, c.y() - yn, zf), Eigen::Vector3d(c.x() - xn, c.y() + yp, zc));
  s.boxes.emplace_back(Eigen::Vector3d(c.x() - xn, c.y() + yp, zf), Eigen::Vector3d(c.x() + xp, c.y() + yp + t, zc));
  s.boxes.emplace_back(Eigen::Vector3d(c.x() - xn, c.y() - yn - t, zf), Eigen::Vector3d(c.x() + xp, c.y() - yn, zc));
  for (int i = 0; i < n_boxes; ++i) {
    const double ang = 2.0 * M_PI * u(rng), r = 1.0 + 4.0 * u(rng);
    const Eigen::Vector3d lo(c.x() + r * std::cos(ang), c.y() + r * std::sin(ang), zf);
    const Eigen::Vector3d size(0.2 + 0.8 * u(rng), 0.2 + 0.8 * u(rng), 0.3 + 1.5 * u(rng));
    s.boxes.emplace_back(lo, lo + size);
  }
  return s;
}

/// World-frame points of one depth frame of `cam` at `world_from_camera`:
/// every used pixel's first return (with the camera's depth quantised to
/// float), a no-return point beyond max range for rays that see nothing, and
/// a fraction `dropout` of random pixels turned into no-return rays.
inline std::vector<Eigen::Vector3f> render_points(const DepthCamera& cam, const Eigen::Isometry3d& world_from_camera,
                                                  const Scene& scene, uint64_t seed, double dropout = 0.02) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Intrinsics& k = cam.intrinsics();
  DepthImage img{k.width, k.height, std::vector<float>(size_t(k.width) * k.height, 0.0f)};
  const Eigen::Vector3d o = world_from_camera.translation();
  for (int v = 0; v < k.height; v += cam.downsample()) {
    for (int x = 0; x < k.width; x += cam.downsample()) {
      const Eigen::Vector3d ray_c = cam.back_project(x, v, 1.0);
      const Eigen::Vector3d dir = (world_from_camera.linear() * ray_c).normalized();
      const double t = scene.cast(o, dir);
      if (!std::isfinite(t) || u(rng) < dropout) continue;  // depth 0: no return
      img.depth[size_t(v) * k.width + x] = static_cast<float>(t / ray_c.norm());  // z-depth
    }
  }
  return cam.depth_to_points(img, world_from_camera, NoReturnPolicy::kMaxRange);
}

}  // namespace coexplore::testing
