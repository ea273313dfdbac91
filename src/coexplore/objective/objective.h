#pragma once
// The interface every information objective implements: the value of a
// candidate viewpoint given the current shared map (paper section III).

#include <Eigen/Geometry>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "coexplore/map/occupancy_grid.h"
#include "coexplore/objective/params.h"
#include "coexplore/objective/ray_pattern.h"
#include "coexplore/sensor/depth_camera.h"

namespace coexplore {

/// Scores candidate viewpoints against a map. Implementations are stateless
/// after construction, so one instance may score from many threads at once.
class Objective {
 public:
  virtual ~Objective() = default;
  /// "csqmi", "roi_csqmi" or "oavi".
  virtual std::string_view name() const = 0;
  /// Information value of a sensor at `world_from_camera` (camera frame: z
  /// forward). Throws std::invalid_argument when the viewpoint is outside the map.
  virtual double score(const OccupancyGrid& map, const Eigen::Isometry3d& world_from_camera) const = 0;
  /// Whether score() reads the cells' obstacle distance (eq. 1). When it does
  /// not, a caller may skip the distance update and get the same scores.
  /// Defaults to true, the safe answer.
  virtual bool reads_distance() const { return true; }
};

/// Scores many viewpoints in parallel (oneTBB); the result does not depend on
/// the number of threads.
std::vector<double> score_viewpoints(const Objective& objective, const OccupancyGrid& map,
                                     std::span<const Eigen::Isometry3d> viewpoints);

/// Builds the objective called `name` ("csqmi", "roi_csqmi" or "oavi") casting
/// `rays` out to params.max_range. Throws std::invalid_argument for an unknown
/// name (quoting it), invalid params or an empty ray pattern.
std::unique_ptr<Objective> make_objective(std::string_view name, const ObjectiveParams& params,
                                          RayPattern rays);

/// The same with the rays a viewpoint casts on maps of `geometry`: a grid over
/// the camera's hfov x vfov at params.resolved_ray_spacing(resolution) for a 3D
/// grid, or an omnidirectional in-plane fan of params.resolved_planar_beams
/// beams for a planar grid.
std::unique_ptr<Objective> make_objective(std::string_view name, const ObjectiveParams& params,
                                          const DepthCamera& camera, const GridGeometry& geometry);

/// The ray pattern the second make_objective overload uses.
RayPattern viewpoint_ray_pattern(const ObjectiveParams& params, const DepthCamera& camera,
                                 const GridGeometry& geometry);

}  // namespace coexplore
