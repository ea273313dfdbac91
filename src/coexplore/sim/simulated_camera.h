#pragma once
// A depth camera simulated by ray casting the ground truth: one ray per used
// pixel, returns converted to world-frame points exactly as DepthCamera's
// depth_to_points would convert the real camera's image.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "coexplore/sensor/depth_camera.h"
#include "coexplore/sim/ray_scene.h"

namespace coexplore {

/// Options of a simulated camera. "Range" is the distance along the ray, the
/// quantity ScanIntegrator truncates at max_range and depth_to_points compares
/// with min_range.
struct SimCameraOptions {
  /// Pixels with no return, or whose return lies beyond max range.
  NoReturnPolicy no_return = NoReturnPolicy::kMaxRange;
  /// Standard deviation (m) of Gaussian noise added to each return's z-depth; 0 = exact.
  double noise_stddev = 0.0;
  /// Extra subsampling on top of the camera's downsampling (every e-th used
  /// column and row); 1 = the exact image path. A speed option for studies.
  int extra_downsample = 1;
  RayBatchMode batch_mode = RayBatchMode::kStream;

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// What one capture produced.
struct CaptureStats {
  int64_t rays = 0;        ///< pixels cast
  int64_t returns = 0;     ///< real returns within [min_range, max_range]
  int64_t no_return = 0;   ///< no hit or beyond max range (emitted or dropped per policy)
  int64_t too_close = 0;   ///< returns closer than min_range, dropped
};

/// A simulated depth camera. Stateless after construction: concurrent calls are safe.
class SimulatedCamera {
 public:
  /// Throws std::invalid_argument for bad options.
  explicit SimulatedCamera(const DepthCamera& camera, SimCameraOptions options = {});

  const DepthCamera& camera() const { return camera_; }
  const SimCameraOptions& options() const { return options_; }
  /// Number of rays one capture casts.
  size_t ray_count() const { return rays_.size(); }
  /// Image pixel (u, v) of ray i.
  Eigen::Vector2i pixel(size_t i) const { return pixels_[i]; }

  /// World-frame points seen from `world_from_camera`: real returns, plus one
  /// point at 1.01 x max range + 1 mm along each no-return ray under kMaxRange.
  /// `seed` drives the noise (one draw per ray, in ray order): same seed, same cloud.
  std::vector<Eigen::Vector3f> capture(const RayScene& scene, const Eigen::Isometry3d& world_from_camera,
                                       uint64_t seed = 0, CaptureStats* stats = nullptr) const;
  /// As above, into `out` (cleared first), to reuse its storage frame after frame.
  void capture(const RayScene& scene, const Eigen::Isometry3d& world_from_camera, uint64_t seed,
               std::vector<Eigen::Vector3f>& out, CaptureStats* stats = nullptr) const;

  /// The full-resolution z-depth image a real camera would deliver at the used
  /// pixels (0 = no return, including returns beyond max range; other pixels 0).
  DepthImage render_depth(const RayScene& scene, const Eigen::Isometry3d& world_from_camera,
                          uint64_t seed = 0) const;

 private:
  // Per-ray range (inf = no return) after noise, and the world directions.
  void cast(const RayScene& scene, const Eigen::Isometry3d& world_from_camera, uint64_t seed,
            std::vector<float>& range, std::vector<Eigen::Vector3f>& dirs_world) const;

  DepthCamera camera_;
  SimCameraOptions options_;
  std::vector<Eigen::Vector3f> rays_;  // camera-frame unit rays of the cast pixels
  std::vector<Eigen::Vector2i> pixels_;
  // Casting order: 4 x 4 pixel tiles, so that Embree's packets hold
  // neighbouring rays; results are scattered back to row-major order.
  std::vector<uint32_t> cast_order_;
};

}  // namespace coexplore
