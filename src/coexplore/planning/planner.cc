#include "coexplore/planning/planner.h"

#include <fmt/format.h>

#include <chrono>
#include <optional>
#include <cmath>
#include <stdexcept>

namespace coexplore {

void PlannerConfig::validate() const {
  primitives.validate();
  collision.validate();
  if (!(planning_rate_hz > 0.0) || !std::isfinite(planning_rate_hz))
    throw std::invalid_argument(
        fmt::format("planning_rate_hz must be positive, got {}", planning_rate_hz));
  if (!(mapping_rate_hz > 0.0) || !std::isfinite(mapping_rate_hz))
    throw std::invalid_argument(
        fmt::format("mapping_rate_hz must be positive, got {}", mapping_rate_hz));
  if (planning_period() > primitives.duration)
    throw std::invalid_argument(fmt::format(
        "planning period 1/planning_rate_hz = {} s exceeds primitives.duration = {} s", planning_period(),
        primitives.duration));
  if (!std::isfinite(min_informative_score))
    throw std::invalid_argument(
        fmt::format("min_informative_score must be finite, got {}", min_informative_score));
}

PlannerConfig PlannerConfig::PaperSim() { return PlannerConfig{}; }

PlannerConfig PlannerConfig::PaperHw() {
  PlannerConfig c;
  c.primitives = PrimitiveLibraryConfig::PaperHw();
  c.collision.robot_radius = 0.25;
  // The arena's ceiling cells are 0.30 m above the flying height and the body
  // radius is 0.256 m: a margin of 0.04 m is what fits under them.
  c.collision.safety_margin = 0.04;
  return c;
}

const char* to_string(PlanOutcome outcome) {
  switch (outcome) {
    case PlanOutcome::kBest: return "best";
    case PlanOutcome::kUninformative: return "uninformative";
    case PlanOutcome::kFallbackTurn: return "fallback_turn";
    case PlanOutcome::kFallbackHover: return "fallback_hover";
    case PlanOutcome::kNoSafeMotion: return "no_safe_motion";
  }
  return "?";
}

int PlanResult::num_feasible_forward() const {
  int n = 0;
  for (int i = 0; i < num_forward; ++i) n += candidates[i].feasible();
  return n;
}

Planner::Planner(const GridGeometry& geometry, PlannerConfig config)
    : config_((config.validate(), std::move(config))),
      library_(config_.primitives),
      checker_(geometry, config_.collision) {}

namespace {
double score_of(const Objective& objective, const OccupancyGrid& map, const MotionPrimitive& p) {
  const double s = objective.score(map, p.end_viewpoint());
  if (!std::isfinite(s))
    throw std::runtime_error(fmt::format("objective {} returned a non-finite score {} for {}",
                                         objective.name(), s, p.describe()));
  return s;
}
}  // namespace

PlanResult Planner::plan(const OccupancyGrid& map, const RobotState& state,
                         const Objective& objective) const {
  const auto t0 = std::chrono::steady_clock::now();
  if (!state.finite()) throw std::invalid_argument("planner: robot state must be finite");
  library_.check_start(state);  // bounds the collision samples, which grow with the speed
  if (!(map.geometry() == checker_.geometry()))
    throw std::invalid_argument("planner: the map's geometry differs from the planner's");
  checker_.validate_start(map, state.position);
  const double step = config_.primitives.sample_step;

  PlanResult out;
  std::vector<MotionPrimitive> fwd = library_.forward(state);
  out.num_forward = static_cast<int>(fwd.size());
  out.candidates.reserve(fwd.size() + 3);
  int best = -1;
  double best_score = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < fwd.size(); ++i) {
    CandidateEvaluation e{std::move(fwd[i]), {}, std::numeric_limits<double>::quiet_NaN()};
    e.collision = checker_.check(map, e.primitive, step);
    if (e.feasible()) {
      e.score = score_of(objective, map, e.primitive);
      if (e.score > best_score) {
        best_score = e.score;
        best = static_cast<int>(i);
      }
    }
    out.candidates.push_back(std::move(e));
  }
  for (MotionPrimitive& p : library_.turn_in_place(state))
    out.candidates.push_back({std::move(p), {}, std::numeric_limits<double>::quiet_NaN()});
  out.candidates.push_back({library_.hover(state), {}, std::numeric_limits<double>::quiet_NaN()});
  const int turn0 = out.num_forward, hover = out.num_forward + 2;

  if (best >= 0 && best_score > config_.min_informative_score) {
    out.chosen = best;
    out.outcome = PlanOutcome::kBest;
  } else if (best >= 0 && config_.when_uninformative == UninformativePolicy::kArgmax) {
    // The paper's plain argmax: the scores still rank the primitives, however small.
    out.chosen = best;
    out.outcome = PlanOutcome::kUninformative;
  } else if (best >= 0 && config_.when_uninformative != UninformativePolicy::kTurn) {
    const std::optional<Eigen::Vector3d> roi =
        config_.when_uninformative == UninformativePolicy::kTowardRoi ? map.roi_centroid() : std::nullopt;
    double best_key[2] = {std::numeric_limits<double>::infinity(), 0.0};
    for (int i = 0; i < out.num_forward; ++i) {
      const CandidateEvaluation& e = out.candidates[i];
      if (!e.feasible()) continue;
      const PrimitiveCommand& c = e.primitive.command();
      const double key[2] = {roi ? (e.primitive.end_state().position - *roi).norm() : std::abs(c.yaw_rate),
                             roi ? 0.0 : std::abs(c.v_z)};
      if (key[0] < best_key[0] || (key[0] == best_key[0] && key[1] < best_key[1])) {
        best_key[0] = key[0], best_key[1] = key[1];
        out.chosen = i;
      }
    }
    out.outcome = PlanOutcome::kUninformative;
  } else {
    // Fallbacks are checked (and, at rest, turns scored) only when needed.
    // Turning: keep the current direction (candidate turn0) while feasible.
    int best_turn = -1;
    double best_turn_score = -std::numeric_limits<double>::infinity();
    const bool turning = state.yaw_rate != 0.0;
    for (int i = turn0; i < turn0 + 2; ++i) {
      CandidateEvaluation& e = out.candidates[i];
      e.collision = checker_.check(map, e.primitive, step);
      if (!e.feasible()) continue;
      if (turning) {
        best_turn = i;
        break;
      }
      e.score = score_of(objective, map, e.primitive);
      if (e.score > best_turn_score) {
        best_turn_score = e.score;
        best_turn = i;
      }
    }
    CandidateEvaluation& h = out.candidates[hover];
    h.collision = checker_.check(map, h.primitive, step);
    if (best_turn >= 0) {
      out.chosen = best_turn;
      out.outcome = PlanOutcome::kFallbackTurn;
    } else {
      out.chosen = hover;
      out.outcome = h.feasible() ? PlanOutcome::kFallbackHover : PlanOutcome::kNoSafeMotion;
    }
  }
  out.planning_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace coexplore
