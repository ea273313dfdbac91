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
};

/// Scores many viewpoints in parallel (oneTBB); the result does not depend on
/// the number of threads.
std::vector<double> score_viewpoints(const Objective& objective, const OccupancyGrid& map,
                                     std::span<const Eigen::Isometry3d> viewpoints);

}  // namespace coexplore
