#pragma once
// The receding-horizon planner: generate the forward-arc primitives from the
// current state, check them against the map, score the end viewpoint of each
// feasible one with an objective and pick the best (paper section III-D).

#include <limits>
#include <vector>

#include "coexplore/map/occupancy_grid.h"
#include "coexplore/objective/objective.h"
#include "coexplore/planning/collision_checker.h"
#include "coexplore/planning/primitive_library.h"

namespace coexplore {

/// What the planner does when feasible forward primitives exist but none is
/// informative (every score <= min_informative_score).
enum class UninformativePolicy {
  kStraight,  ///< fly the feasible forward primitive closest to straight and level
  kTurn,      ///< turn in place, as when nothing forward is feasible
  kTowardRoi, ///< fly the feasible forward primitive ending closest to the ROI's centroid
  kArgmax,    ///< fly the best-scoring feasible forward primitive anyway (ties: lowest index)
};

/// Everything the planner is configured with.
struct PlannerConfig {
  PrimitiveLibraryConfig primitives = PrimitiveLibraryConfig::PaperSim();
  CollisionConfig collision;
  double planning_rate_hz = 1.0;   ///< Hz; the robot flies 1/rate s of the chosen primitive
  double mapping_rate_hz = 10.0;   ///< Hz; depth frames integrated per second (used by the simulator)
  /// A forward primitive is informative only when its score exceeds this.
  double min_informative_score = 0.0;
  /// METHOD.md §8.2 keeps the turn/hover fallbacks for "nothing forward is
  /// feasible"; with nothing informative in reach the robot keeps flying,
  /// back toward the region the human asked about.
  UninformativePolicy when_uninformative = UninformativePolicy::kTowardRoi;

  double planning_period() const { return 1.0 / planning_rate_hz; }
  double mapping_period() const { return 1.0 / mapping_rate_hz; }
  /// Throws std::invalid_argument naming the bad value: non-positive rates, a
  /// planning period longer than the primitive duration (the robot would fly
  /// past the checked part), a non-finite threshold, or a bad sub-config.
  void validate() const;
  /// Table I simulation / hardware settings.
  static PlannerConfig PaperSim();
  static PlannerConfig PaperHw();
};

/// How the chosen primitive was arrived at.
enum class PlanOutcome {
  kBest,           ///< the best-scoring feasible forward primitive, score > threshold
  kUninformative,  ///< no forward primitive informative: chosen by when_uninformative
  kFallbackTurn,   ///< no feasible (or, under kTurn, informative) forward primitive: turn in place
  kFallbackHover,  ///< nor a feasible turn: hover (brake and hold)
  kNoSafeMotion,   ///< not even hovering passes the check; hover is returned anyway
};

/// "best", "uninformative", "fallback_turn", "fallback_hover", "no_safe_motion".
const char* to_string(PlanOutcome outcome);

/// One candidate's check and score.
struct CandidateEvaluation {
  MotionPrimitive primitive;
  CollisionResult collision;
  /// NaN when not scored (infeasible, or a fallback that was not needed).
  double score = std::numeric_limits<double>::quiet_NaN();
  bool feasible() const { return collision.feasible(); }
  bool scored() const { return score == score; }
};

/// The result of one planning step.
struct PlanResult {
  /// The forward primitives in library order, then the two turn-in-place
  /// primitives (the current turn direction first), then hover.
  std::vector<CandidateEvaluation> candidates;
  int num_forward = 0;
  int chosen = -1;  ///< index into candidates
  PlanOutcome outcome = PlanOutcome::kNoSafeMotion;
  double planning_ms = 0.0;  ///< wall time of plan() (steady_clock)

  const MotionPrimitive& chosen_primitive() const { return candidates[chosen].primitive; }
  double chosen_score() const { return candidates[chosen].score; }
  int num_feasible_forward() const;
};

/// Chooses primitives on maps of one geometry. Stateless between calls: the
/// same map, state and objective always give the same choice.
class Planner {
 public:
  /// Validates the config.
  Planner(const GridGeometry& geometry, PlannerConfig config);

  const PlannerConfig& config() const { return config_; }
  const PrimitiveLibrary& library() const { return library_; }
  const CollisionChecker& checker() const { return checker_; }

  /// One planning step. Every forward primitive is checked; the feasible ones
  /// are scored at their end viewpoint (camera_pose_from_yaw of the end
  /// position and yaw), serially, in order. The highest score wins; among
  /// equal scores the lowest index (strict > in library order). When feasible
  /// forward primitives exist but none scores above min_informative_score,
  /// kStraight takes the one with the smallest |yaw rate|, then |v_z|,
  /// kTowardRoi the one ending closest to the ROI's centroid (kStraight for a
  /// map without ROI cells). When
  /// none is feasible (or under kTurn): a turn in place, continuing the
  /// current turn direction while that is feasible (choosing by score each
  /// second makes the robot rock left-right in front of a wall for ever), at
  /// rest the higher-scoring one (ties: left), else hover if it is feasible,
  /// else hover flagged kNoSafeMotion. Throws std::invalid_argument for a
  /// non-finite state, one beyond the start-state bound
  /// (PrimitiveLibrary::check_start), a start outside the map or in an occupied cell, or a map
  /// of another geometry; std::runtime_error if the objective returns a
  /// non-finite score.
  PlanResult plan(const OccupancyGrid& map, const RobotState& state, const Objective& objective) const;

 private:
  PlannerConfig config_;
  PrimitiveLibrary library_;
  CollisionChecker checker_;
};

}  // namespace coexplore
