#pragma once
// Pinhole depth-camera model: intrinsics, range limits, downsampling, rays,
// and conversion between depth images and point clouds.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace coexplore {

/// A depth image in metres, row-major; 0 (or non-finite) means no return.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth;
  float at(int u, int v) const { return depth[static_cast<size_t>(v) * width + u]; }
};

/// What a pixel with no return becomes when converted to points.
enum class NoReturnPolicy {
  kIgnore,    ///< dropped
  kMaxRange,  ///< a ray to beyond max range: clears free space, marks nothing
};

/// Pinhole camera intrinsics in pixels. Pixel centres sit at integer (u, v),
/// the image spans [-0.5, width - 0.5] x [-0.5, height - 0.5].
struct Intrinsics {
  int width = 848;
  int height = 480;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

/// Limits of check_intrinsics: a side, the pixel count (so that a pixel index
/// fits an int) and the angle of a corner ray off the optical axis.
inline constexpr int kMaxCameraSide = 65536;
inline constexpr int64_t kMaxCameraPixels = int64_t{1} << 28;
inline constexpr double kMaxRayAngleDeg = 89.9;

/// Throws std::invalid_argument naming the bad value unless `k` is a pinhole
/// camera: sizes in [1, kMaxCameraSide] with at most kMaxCameraPixels pixels,
/// positive finite focal lengths, a finite principal point, and every pixel
/// ray within kMaxRayAngleDeg of the optical axis.
void check_intrinsics(const Intrinsics& k);

/// Whether `metres_per_unit`, the scale of a 16-bit depth image, lies in
/// (0, 1]: a unit longer than a metre (65 km of range) is no depth camera's,
/// and a scale that is not positive and finite would turn every depth into
/// "no return" without a word.
bool valid_depth_scale(double metres_per_unit);
/// What valid_depth_scale requires, for messages.
inline constexpr const char* kDepthScaleRule = "must be positive, at most 1 m per unit";
/// Throws std::invalid_argument "depth_scale must be ..., got X" unless valid_depth_scale.
void check_depth_scale(double metres_per_unit);

/// A depth camera: intrinsics, min/max range and a downsampling factor k
/// (every k-th pixel in both axes is used).
class DepthCamera {
 public:
  /// Throws std::invalid_argument for intrinsics check_intrinsics refuses,
  /// ranges (min < max required) or downsampling.
  DepthCamera(const Intrinsics& intrinsics, double min_range, double max_range, int downsample = 1);
  /// Intrinsics from horizontal/vertical field of view (radians), centred principal point.
  static DepthCamera FromFov(int width, int height, double hfov_rad, double vfov_rad,
                             double min_range, double max_range, int downsample = 1);
  /// Intel RealSense D455 depth stream: 848 x 480, 87 x 58 degrees.
  static DepthCamera D455(double max_range, int downsample, double min_range = 0.1);

  const Intrinsics& intrinsics() const { return k_; }
  double min_range() const { return min_range_; }
  double max_range() const { return max_range_; }
  int downsample() const { return ds_; }
  /// Number of used pixel columns / rows after downsampling.
  int cols() const { return (k_.width + ds_ - 1) / ds_; }
  int rows() const { return (k_.height + ds_ - 1) / ds_; }
  /// Full horizontal / vertical field of view (radians) between the image edges.
  double hfov() const;
  double vfov() const;

  /// Camera-frame point at z-depth `depth` through pixel (u, v).
  Eigen::Vector3d back_project(double u, double v, double depth) const {
    return {(u - k_.cx) / k_.fx * depth, (v - k_.cy) / k_.fy * depth, depth};
  }
  /// Pixel of a camera-frame point in front of the camera, if any.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const;
  /// Unit ray directions (camera frame) of the used pixels, row-major.
  std::vector<Eigen::Vector3f> unit_rays() const;

  /// World-frame points of a depth image, every k-th pixel. Zero or non-finite
  /// depths follow `no_return` (kMaxRange emits a point just beyond max range);
  /// returns closer than min_range are dropped; returns beyond max range are
  /// kept for the integrator to truncate.
  std::vector<Eigen::Vector3f> depth_to_points(const DepthImage& image,
                                               const Eigen::Isometry3d& world_from_camera,
                                               NoReturnPolicy no_return) const;
  /// Renders camera-frame points into a full-resolution z-buffer (nearest wins).
  DepthImage points_to_depth(const std::vector<Eigen::Vector3f>& points_camera) const;

 private:
  Intrinsics k_;
  double min_range_, max_range_;
  int ds_;
};

/// "the per-pixel buffers of a W x H camera (downsample d)": what runs out
/// when a camera's rays, points or images cannot be allocated.
std::string pixel_buffers_of(const DepthCamera& camera);

}  // namespace coexplore
