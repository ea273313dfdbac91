#include "coexplore/sensor/depth_camera.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/base/allocation.h"

namespace coexplore {

bool valid_depth_scale(double metres_per_unit) { return metres_per_unit > 0.0 && metres_per_unit <= 1.0; }

void check_depth_scale(double metres_per_unit) {
  if (!valid_depth_scale(metres_per_unit)) {
    throw std::invalid_argument(fmt::format("depth_scale {}, got {}", kDepthScaleRule, metres_per_unit));
  }
}

void check_intrinsics(const Intrinsics& k) {
  if (k.width <= 0 || k.height <= 0) {
    throw std::invalid_argument(fmt::format("camera size must be positive, got {}x{}", k.width, k.height));
  }
  if (k.width > kMaxCameraSide || k.height > kMaxCameraSide ||
      static_cast<int64_t>(k.width) * k.height > kMaxCameraPixels) {
    throw std::invalid_argument(fmt::format("camera size {}x{} is beyond {} a side or {} pixels", k.width, k.height,
                                            kMaxCameraSide, kMaxCameraPixels));
  }
  if (!(k.fx > 0 && k.fy > 0 && std::isfinite(k.fx) && std::isfinite(k.fy))) {
    throw std::invalid_argument(fmt::format("focal lengths must be positive, got fx {} fy {}", k.fx, k.fy));
  }
  if (!(std::isfinite(k.cx) && std::isfinite(k.cy))) {
    throw std::invalid_argument("principal point is not finite");
  }
  // A pinhole image spans less than 180 degrees: a ray near 90 degrees (a
  // focal length of a few millipixels, a principal point far off the image)
  // would back-project depths to points at infinity.
  const double tan_limit = std::tan(kMaxRayAngleDeg * M_PI / 180.0);
  const double sx = std::max(std::fabs(-0.5 - k.cx), std::fabs(k.width - 0.5 - k.cx)) / k.fx;
  const double sy = std::max(std::fabs(-0.5 - k.cy), std::fabs(k.height - 0.5 - k.cy)) / k.fy;
  if (!(sx <= tan_limit && sy <= tan_limit)) {
    throw std::invalid_argument(fmt::format(
        "an image corner lies {:.4g} degrees off the optical axis (at most {}): fx {} fy {} cx {} cy {} for {}x{}",
        std::atan(std::max(sx, sy)) * 180.0 / M_PI, kMaxRayAngleDeg, k.fx, k.fy, k.cx, k.cy, k.width, k.height));
  }
}

DepthCamera::DepthCamera(const Intrinsics& k, double min_range, double max_range, int downsample)
    : k_(k), min_range_(min_range), max_range_(max_range), ds_(downsample) {
  check_intrinsics(k);
  if (!(min_range >= 0 && max_range > min_range && std::isfinite(max_range))) {
    throw std::invalid_argument(
        fmt::format("camera range must satisfy 0 <= min < max, got [{}, {}]", min_range, max_range));
  }
  if (downsample < 1) {
    throw std::invalid_argument(fmt::format("downsampling must be >= 1, got {}", downsample));
  }
}

DepthCamera DepthCamera::FromFov(int width, int height, double hfov, double vfov, double min_range,
                                 double max_range, int downsample) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument(fmt::format("camera size must be positive, got {}x{}", width, height));
  }
  if (!(hfov > 0 && hfov < M_PI && vfov > 0 && vfov < M_PI)) {
    throw std::invalid_argument(fmt::format("field of view must be in (0, pi), got {} x {}", hfov, vfov));
  }
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = 0.5 * width / std::tan(0.5 * hfov);
  k.fy = 0.5 * height / std::tan(0.5 * vfov);
  k.cx = 0.5 * width - 0.5;
  k.cy = 0.5 * height - 0.5;
  return DepthCamera(k, min_range, max_range, downsample);
}

DepthCamera DepthCamera::D455(double max_range, int downsample, double min_range) {
  return FromFov(848, 480, 87.0 * M_PI / 180.0, 58.0 * M_PI / 180.0, min_range, max_range, downsample);
}

// Angles to the two image edges (-0.5 and size - 0.5), so an off-centre
// principal point is handled too.
double DepthCamera::hfov() const {
  return std::atan((k_.cx + 0.5) / k_.fx) + std::atan((k_.width - 0.5 - k_.cx) / k_.fx);
}
double DepthCamera::vfov() const {
  return std::atan((k_.cy + 0.5) / k_.fy) + std::atan((k_.height - 0.5 - k_.cy) / k_.fy);
}

std::optional<Eigen::Vector2d> DepthCamera::project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 0.0)) return std::nullopt;
  return Eigen::Vector2d(k_.fx * p.x() / p.z() + k_.cx, k_.fy * p.y() / p.z() + k_.cy);
}

std::vector<Eigen::Vector3f> DepthCamera::unit_rays() const {
  std::vector<Eigen::Vector3f> rays;
  const auto buffers = [this] { return pixel_buffers_of(*this); };
  naming_out_of_memory(buffers, [&] { rays.reserve(static_cast<size_t>(rows()) * cols()); });
  for (int v = 0; v < k_.height; v += ds_) {
    for (int u = 0; u < k_.width; u += ds_) {
      rays.push_back(back_project(u, v, 1.0).normalized().cast<float>());
    }
  }
  return rays;
}

std::vector<Eigen::Vector3f> DepthCamera::depth_to_points(const DepthImage& image,
                                                          const Eigen::Isometry3d& world_from_camera,
                                                          NoReturnPolicy no_return) const {
  if (image.width != k_.width || image.height != k_.height ||
      image.depth.size() != static_cast<size_t>(image.width) * image.height) {
    throw std::invalid_argument(fmt::format("depth image is {}x{}, camera expects {}x{}", image.width,
                                            image.height, k_.width, k_.height));
  }
  std::vector<Eigen::Vector3f> out;
  const auto buffers = [this] { return pixel_buffers_of(*this); };
  naming_out_of_memory(buffers, [&] { out.reserve(static_cast<size_t>(rows()) * cols()); });
  const double beyond = max_range_ * 1.01 + 1e-3;
  for (int v = 0; v < k_.height; v += ds_) {
    for (int u = 0; u < k_.width; u += ds_) {
      const double z = image.at(u, v);
      Eigen::Vector3d pc = back_project(u, v, z);
      if (!(std::isfinite(z) && z > 0.0)) {
        // No return: free space out to max range, or nothing.
        if (no_return == NoReturnPolicy::kIgnore) continue;
        pc = back_project(u, v, 1.0).normalized() * beyond;
      } else if (pc.norm() < min_range_) {
        continue;  // closer than the sensor can measure: not a reading
      }
      // Returns beyond max range are kept: the integrator truncates them.
      out.push_back((world_from_camera * pc).cast<float>());
    }
  }
  return out;
}

DepthImage DepthCamera::points_to_depth(const std::vector<Eigen::Vector3f>& points) const {
  const auto buffers = [this] { return pixel_buffers_of(*this); };
  DepthImage img{k_.width, k_.height, filled_vector(static_cast<size_t>(k_.width) * k_.height, 0.0f, buffers)};
  for (const auto& pf : points) {
    const Eigen::Vector3d p = pf.cast<double>();
    if (!p.allFinite()) continue;
    const auto px = project(p);
    if (!px) continue;
    const int u = static_cast<int>(std::lround(px->x()));
    const int v = static_cast<int>(std::lround(px->y()));
    if (u < 0 || v < 0 || u >= k_.width || v >= k_.height) continue;
    float& d = img.depth[static_cast<size_t>(v) * k_.width + u];
    if (d == 0.0f || p.z() < d) d = static_cast<float>(p.z());
  }
  return img;
}

std::string pixel_buffers_of(const DepthCamera& camera) {
  return fmt::format("the per-pixel buffers of a {} x {} camera (downsample {})", camera.intrinsics().width,
                     camera.intrinsics().height, camera.downsample());
}

}  // namespace coexplore
