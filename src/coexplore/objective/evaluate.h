#pragma once
// Every objective of one viewpoint from a single traversal of its rays, with
// OAVI's terms separately (used by the 2D heatmaps and by tests).

#include <Eigen/Geometry>

#include "coexplore/map/occupancy_grid.h"
#include "coexplore/objective/beam.h"
#include "coexplore/objective/params.h"
#include "coexplore/objective/ray_pattern.h"

namespace coexplore {

/// How an observed cell's log-odds becomes the o and H the objectives use
/// (ObjectiveParams::clamped_cells_certain with the map's clamping bounds).
struct ClampRule {
  double free_at_or_below;      ///< log-odds at or below which a cell is certain free
  double occupied_at_or_above;  ///< log-odds at or above which a cell is certain occupied
  bool certain;                 ///< false: every cell keeps its probability
  /// The rule `params` asks for on a map of `model` (OccupancyGrid::model()).
  static ClampRule from(const ObjectiveParams& params, const OccupancyModel& model);
};

/// Occupancy probability and entropy (bits) of an observed cell.
struct CellOccupancy {
  double o;
  double entropy;
};

/// The o and H of an observed cell of log-odds `l`: o = 0 and H = 0 at or below
/// the lower clamp, o = 1 and H = 0 at or above the upper one when rule.certain,
/// else o = 1 / (1 + e^-l) and H(o). (An unknown cell is o = 0.5, H = 1.)
CellOccupancy cell_occupancy(float l, const ClampRule& rule);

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
