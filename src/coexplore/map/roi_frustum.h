#pragma once
// The region of interest conveyed by the human's view: the camera frustum out
// to the human's range, restricted to the central fraction of the image.

#include <Eigen/Geometry>
#include <array>

#include "coexplore/map/occupancy_grid.h"
#include "coexplore/sensor/depth_camera.h"

namespace coexplore {

/// A view pyramid: apex at the camera centre and a planar far rectangle at
/// z-depth `range`, from back-projecting the corners of the central window
/// (fraction p of the image width and height) of the intrinsics. In a 2D grid
/// it is the wedge in the grid's plane through the optical axis.
class RoiFrustum {
 public:
  /// Throws std::invalid_argument for fov_fraction outside (0, 1] or a
  /// non-positive range.
  RoiFrustum(const DepthCamera& camera, const Eigen::Isometry3d& world_from_camera, double range,
             double fov_fraction, bool planar = false);

  /// Apex, then far corners 1..4 (top-left, top-right, bottom-right, bottom-left
  /// in the image). In planar mode corners 1 and 2 are the left/right far points
  /// and 3 the far point on the optical axis.
  const std::array<Eigen::Vector3d, 5>& vertices() const { return v_; }
  bool planar() const { return planar_; }

  /// Inside the union of the two tetrahedra (apex,1,2,3) and (apex,1,3,4) — or,
  /// in 2D, the two triangles split on the optical axis. Boundary inclusive.
  bool contains(const Eigen::Vector3d& p) const;
  /// Volume (3D) or area (2D) of the region.
  double measure() const;
  Eigen::AlignedBox3d bounds() const;

 private:
  std::array<Eigen::Vector3d, 5> v_;
  bool planar_;
};

/// Marks roi = true on every cell whose centre lies inside the frustum (visible
/// or occluded); returns how many cells it newly marked.
int64_t mark_roi(OccupancyGrid& grid, const RoiFrustum& frustum);

}  // namespace coexplore
