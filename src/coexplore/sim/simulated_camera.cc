#include "coexplore/sim/simulated_camera.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "coexplore/base/allocation.h"

namespace coexplore {

void SimCameraOptions::validate() const {
  if (!(noise_stddev >= 0 && std::isfinite(noise_stddev))) {
    throw std::invalid_argument(fmt::format("range noise must be >= 0, got {}", noise_stddev));
  }
  if (extra_downsample < 1) {
    throw std::invalid_argument(fmt::format("extra downsampling must be >= 1, got {}", extra_downsample));
  }
}

SimulatedCamera::SimulatedCamera(const DepthCamera& camera, SimCameraOptions options) try
    : camera_(camera), options_(options) {
  options_.validate();
  const Intrinsics& k = camera_.intrinsics();
  // The used pixels: every k-th (the camera's downsampling); with extra
  // subsampling e, ceil((n - 1) / e) + 1 pixels per axis spread evenly from the
  // first to the last pixel of the image, so the subsampled rays span the whole
  // FoV (a subset of the k-th pixels would leave a margin uncovered; the study's
  // equivalence test in study/test/trial_test.cc measures the difference).
  auto axis = [&](int size) {
    std::vector<int> px;
    const int ds = camera_.downsample(), e = options_.extra_downsample;
    if (e == 1) {
      for (int p = 0; p < size; p += ds) px.push_back(p);
      return px;
    }
    const int used = (size + ds - 1) / ds;
    const int n = std::max(2, (used - 1 + e - 1) / e + 1);
    for (int i = 0; i < n; ++i) px.push_back(static_cast<int>(std::lround(double(i) * (size - 1) / (n - 1))));
    return px;
  };
  const std::vector<int> us = axis(k.width), vs = axis(k.height);
  rays_.reserve(us.size() * vs.size());  // all at once: a camera too large fails before filling memory
  pixels_.reserve(us.size() * vs.size());
  for (int v : vs) {
    for (int u : us) {
      // Same construction as DepthCamera::unit_rays(), so both agree bit for bit.
      rays_.push_back(camera_.back_project(u, v, 1.0).normalized().cast<float>());
      pixels_.emplace_back(u, v);
    }
  }
  const int cols = static_cast<int>(us.size()), rows = static_cast<int>(vs.size());
  constexpr int kTile = 4;
  cast_order_.reserve(rays_.size());
  for (int tr = 0; tr < rows; tr += kTile) {
    for (int tc = 0; tc < cols; tc += kTile) {
      for (int r = tr; r < std::min(rows, tr + kTile); ++r) {
        for (int c = tc; c < std::min(cols, tc + kTile); ++c) cast_order_.push_back(uint32_t(r * cols + c));
      }
    }
  }
} catch (const std::bad_alloc&) {
  throw_out_of_memory(pixel_buffers_of(camera));
}

void SimulatedCamera::cast(const RayScene& scene, const Eigen::Isometry3d& pose, uint64_t seed,
                           std::vector<float>& range, std::vector<Eigen::Vector3f>& dirs) const {
  const size_t n = rays_.size();
  const Eigen::Matrix3f r = pose.linear().cast<float>();
  const Eigen::Vector3f origin = pose.translation().cast<float>();
  thread_local std::vector<Eigen::Vector3f> tiled_dirs;
  thread_local std::vector<float> tiled_range;
  tiled_dirs.resize(n);
  tiled_range.resize(n);
  dirs.resize(n);
  for (size_t i = 0; i < n; ++i) dirs[i] = r * rays_[i];
  for (size_t i = 0; i < n; ++i) tiled_dirs[i] = dirs[cast_order_[i]];
  const double sigma = options_.noise_stddev;
  // Cast a little past max range so that noise can bring a return back inside.
  const float tfar = static_cast<float>(camera_.max_range() + 6.0 * sigma);
  scene.cast_from(origin, tiled_dirs, 0.0f, tfar, tiled_range, options_.batch_mode);
  range.resize(n);
  for (size_t i = 0; i < n; ++i) range[cast_order_[i]] = tiled_range[i];
  if (sigma > 0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, sigma);
    for (size_t i = 0; i < n; ++i) {
      const double e = noise(rng);  // drawn for every ray: the stream never depends on hits
      if (!std::isfinite(range[i])) continue;
      const double cos_z = rays_[i].z();  // range -> z-depth factor
      const double z = range[i] * cos_z + e;
      range[i] = z > 0 ? static_cast<float>(z / cos_z) : 0.0f;
    }
  }
}

void SimulatedCamera::capture(const RayScene& scene, const Eigen::Isometry3d& pose, uint64_t seed,
                              std::vector<Eigen::Vector3f>& out, CaptureStats* stats) const {
  thread_local std::vector<float> range;
  thread_local std::vector<Eigen::Vector3f> dirs;
  naming_out_of_memory([this] { return pixel_buffers_of(camera_); }, [&] {
    cast(scene, pose, seed, range, dirs);
    out.clear();
    out.reserve(rays_.size());
  });
  CaptureStats s;
  s.rays = static_cast<int64_t>(rays_.size());
  const Eigen::Vector3f origin = pose.translation().cast<float>();
  const float min_r = static_cast<float>(camera_.min_range());
  const float max_r = static_cast<float>(camera_.max_range());
  const float beyond = static_cast<float>(camera_.max_range() * 1.01 + 1e-3);
  for (size_t i = 0; i < rays_.size(); ++i) {
    const float t = range[i];
    if (t < min_r) {
      ++s.too_close;
    } else if (t <= max_r) {
      ++s.returns;
      out.push_back(origin + dirs[i] * t);
    } else {
      ++s.no_return;
      if (options_.no_return == NoReturnPolicy::kMaxRange) out.push_back(origin + dirs[i] * beyond);
    }
  }
  if (stats) *stats = s;
}

std::vector<Eigen::Vector3f> SimulatedCamera::capture(const RayScene& scene, const Eigen::Isometry3d& pose,
                                                      uint64_t seed, CaptureStats* stats) const {
  std::vector<Eigen::Vector3f> out;
  capture(scene, pose, seed, out, stats);
  return out;
}

DepthImage SimulatedCamera::render_depth(const RayScene& scene, const Eigen::Isometry3d& pose,
                                         uint64_t seed) const {
  std::vector<float> range;
  std::vector<Eigen::Vector3f> dirs;
  const Intrinsics& k = camera_.intrinsics();
  DepthImage img = naming_out_of_memory([this] { return pixel_buffers_of(camera_); }, [&] {
    cast(scene, pose, seed, range, dirs);
    return DepthImage{k.width, k.height, std::vector<float>(static_cast<size_t>(k.width) * k.height, 0.0f)};
  });
  for (size_t i = 0; i < rays_.size(); ++i) {
    const float t = range[i];
    if (!(t <= camera_.max_range())) continue;  // no return
    img.depth[static_cast<size_t>(pixels_[i].y()) * k.width + pixels_[i].x()] = t * rays_[i].z();
  }
  return img;
}

}  // namespace coexplore
