#pragma once
// Every objective of one viewpoint from a single traversal of its rays, with
// OAVI's terms separately (used by the 2D heatmaps and by tests).

#include <Eigen/Geometry>

#include "coexplore/map/occupancy_grid.h"
#include "coexplore/objective/beam.h"
#include "coexplore/objective/params.h"
#include "coexplore/objective/rays.h"

namespace coexplore {

/// All objective values of one viewpoint (sums over its rays).
struct ViewpointEvaluation {
  double csqmi = 0.0;
  double roi_csqmi = 0.0;
  OaviTerms oavi;  ///< OAVI and the sums of I_UA, I_ROI and I_PA
};

/// Which objectives evaluate_viewpoint computes.
struct EvaluationMask {
  bool csqmi = true;
  bool roi_csqmi = true;
  bool oavi = true;
};

/// Casts `rays` from `world_from_camera` and evaluates the selected objectives.
/// Throws std::invalid_argument when the viewpoint is outside the map.
ViewpointEvaluation evaluate_viewpoint(const OccupancyGrid& map, const Eigen::Isometry3d& world_from_camera,
                                       const RayPattern& rays, const ObjectiveParams& params,
                                       EvaluationMask mask = {});

/// Throws std::invalid_argument naming the position unless it lies inside the map.
void check_viewpoint_inside(const OccupancyGrid& map, const Eigen::Vector3d& position);

}  // namespace coexplore
