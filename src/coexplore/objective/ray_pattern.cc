#include "coexplore/objective/ray_pattern.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coexplore {

RayPattern camera_ray_pattern(double hfov, double vfov, double spacing) {
  if (!(hfov > 0 && hfov < M_PI && vfov > 0 && vfov < M_PI)) {
    throw std::invalid_argument(fmt::format("field of view must be in (0, pi), got {} x {}", hfov, vfov));
  }
  if (!(spacing > 0 && std::isfinite(spacing))) {
    throw std::invalid_argument(fmt::format("ray spacing must be positive, got {}", spacing));
  }
  const int nh = std::max(1, static_cast<int>(std::ceil(hfov / spacing - 1e-9)));
  const int nv = std::max(1, static_cast<int>(std::ceil(vfov / spacing - 1e-9)));
  RayPattern r;
  r.directions.reserve(static_cast<size_t>(nh) * nv);
  for (int iv = 0; iv < nv; ++iv) {
    const double b = -0.5 * vfov + (iv + 0.5) * vfov / nv;
    for (int ih = 0; ih < nh; ++ih) {
      const double a = -0.5 * hfov + (ih + 0.5) * hfov / nh;
      r.directions.push_back(Eigen::Vector3d(std::tan(a), std::tan(b), 1.0).normalized());
    }
  }
  return r;
}

RayPattern planar_fan_pattern(int beams) {
  if (beams < 1) throw std::invalid_argument(fmt::format("beam count must be positive, got {}", beams));
  RayPattern r;
  r.world_frame = true;
  r.directions.reserve(beams);
  for (int k = 0; k < beams; ++k) {
    const double th = 2.0 * M_PI * (k + 0.5) / beams;
    r.directions.emplace_back(std::cos(th), std::sin(th), 0.0);
  }
  return r;
}

}  // namespace coexplore
