#pragma once
// Collision checking of motion primitives against the occupancy grid: a
// sphere of the robot's radius at samples no further apart than half a cell
// must keep a safety margin from occupied cells, stay in the map and (by
// default) out of unknown space. The cells the robot covers at the start
// count as free.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "coexplore/map/occupancy_grid.h"
#include "coexplore/planning/motion_primitive.h"

namespace coexplore {

/// What unknown (never observed) cells are to the robot.
enum class UnknownPolicy {
  kBlocked,  ///< unknown space is never entered (default)
  kFree,     ///< unknown space is flown through like free space
};

/// Parameters of the collision check.
struct CollisionConfig {
  double robot_radius = 0.3;                    ///< m, radius of the sphere around the robot
  /// m, extra clearance kept from every occupied cell. A thin obstacle that
  /// ends partway into a cell can leave that cell free in the map (rays
  /// grazing past the end outnumber the hits); half a cell of margin keeps
  /// the sphere off such an end. Unknown cells and the map's faces need none
  /// (the sphere never enters them). The default is half the paper's 0.3 m cell.
  double safety_margin = 0.15;
  UnknownPolicy unknown = UnknownPolicy::kBlocked;
  /// Cells the robot's body touches at the start of a primitive count as free
  /// (the robot is there, so they cannot be solid; they are often unseen).
  /// Cells only within the margin at the start block only the samples that
  /// come closer to them, so a robot that finds itself too close to an
  /// obstacle can hover, turn and back away, never approach.
  bool start_footprint_free = true;

  /// Throws std::invalid_argument for a non-positive or non-finite radius or a
  /// margin that is negative or not finite.
  void validate() const;
};

/// Why a primitive is (in)feasible.
enum class CollisionReason { kNone, kOccupied, kUnknown, kOutOfBounds, kVerticalInPlanarMap };

/// "none", "occupied", "unknown", "out_of_bounds", "vertical_in_planar_map".
const char* to_string(CollisionReason reason);

/// The outcome of checking one primitive: the first failing sample, if any.
struct CollisionResult {
  CollisionReason reason = CollisionReason::kNone;
  int sample = -1;        ///< index of the first failing sample
  double time = -1.0;     ///< s, its time along the primitive
  CellIndex cell{0, 0, 0};  ///< the blocking cell (may be outside the grid for kOutOfBounds)
  bool feasible() const { return reason == CollisionReason::kNone; }
};

/// The cells near a primitive's start that do not block it as others do.
struct StartExemption {
  std::vector<CellIndex> body;    ///< touched by the body sphere: free
  std::vector<CellIndex> margin;  ///< only within the margin: block samples closer than the start
  std::vector<double> margin_distance2;  ///< the start's squared distance to each margin cell
};

/// Checks spheres and primitives against one grid geometry. The stencil of
/// cell offsets that a sphere centred anywhere in a cell can touch is
/// precomputed; each candidate cell is first tested for being blocked (a flag
/// and a log-odds read) and only blocked cells get the exact sphere-box test.
class CollisionChecker {
 public:
  /// Validates the config; throws std::invalid_argument when the checked
  /// sphere is wider than the map.
  CollisionChecker(const GridGeometry& geometry, const CollisionConfig& config);

  const CollisionConfig& config() const { return config_; }
  const GridGeometry& geometry() const { return geom_; }
  /// The radius each sample is checked with against occupied cells:
  /// sqrt(r^2 + (res/4)^2) + 1 mm + margin, so that the sphere of radius r
  /// keeps the margin between samples (res/2 apart) too.
  double checked_radius() const { return checked_radius_; }
  /// The radius against unknown cells and the map's faces, and the robot's
  /// body at a start: the checked radius without the margin.
  double body_radius() const { return checked_radius_ - config_.safety_margin; }
  /// Offsets (relative to the cell holding the centre) the checked sphere may touch.
  const std::vector<CellIndex>& stencil() const { return stencil_; }

  /// Sample spacing actually used for a requested step: min(step, res / 2).
  double effective_spacing(double step) const;
  /// The cells (possibly outside the grid) whose box the checked sphere at p touches.
  std::vector<CellIndex> footprint(const Eigen::Vector3d& p) const;
  /// Throws std::invalid_argument when p is outside the map or in an occupied cell.
  void validate_start(const OccupancyGrid& map, const Eigen::Vector3d& p) const;

  /// The body and margin cells of a start at p (see CollisionConfig::start_footprint_free).
  StartExemption start_exemption(const Eigen::Vector3d& p) const;

  /// Checks the sphere at each sample in order, with `exempt`'s cells treated
  /// as it says.
  CollisionResult check_samples(const OccupancyGrid& map, std::span<const Eigen::Vector3d> samples,
                                const StartExemption& exempt) const;
  /// Checks a primitive sampled at effective_spacing(step), with the start
  /// exemption of its start when config().start_footprint_free. In a planar
  /// grid any vertical motion is infeasible and z is ignored.
  CollisionResult check(const OccupancyGrid& map, const MotionPrimitive& primitive, double step) const;

 private:
  // Squared distance from p to the box of cell c (in-plane only for planar grids).
  double box_distance2(const Eigen::Vector3d& p, const CellIndex& c) const;
  // The cells whose box a sphere of radius r <= checked_radius() at p touches.
  std::vector<CellIndex> cells_within(const Eigen::Vector3d& p, double r) const;

  GridGeometry geom_;
  CollisionConfig config_;
  std::vector<CellIndex> stencil_;
  std::vector<int64_t> stencil_linear_;  // linear-index deltas of stencil_
  int reach_ = 0;                        // max |offset| along any axis
  double checked_radius_ = 0.0;
};

}  // namespace coexplore
