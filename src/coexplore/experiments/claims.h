#pragma once
// The paper's claims (METHOD.md §9.2) as one table of rules, each judged on a
// study's per-(environment, objective) statistics by one function. report.md
// prints the table, so every threshold a verdict rests on is in the report.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "coexplore/experiments/aggregate.h"

namespace coexplore {

enum class Verdict { kReproduced, kDirectionOnly, kNotReproduced, kNotTestable };
/// The verdict as report.md prints it.
const char* to_string(Verdict v);

/// What a rule measures in one (environment, objective) group.
enum class Quantity {
  kRoiReductionAt,         ///< H_roi(0) - H_roi(t), bits
  kRoiMean,                ///< H_roi averaged over the trial's seconds, bits
  kTimeInRoi,              ///< time_in_roi_fraction (mean over seeds)
  kMapMeanReduction,       ///< H_map(0) - H_map averaged over the trial's seconds, bits
  kMapReductionAt,         ///< H_map(0) - H_map(t), bits
  kEarlyOccludedDistance,  ///< early_occluded_distance_m (mean over seeds)
  kPlanMs,                 ///< planning time, mean of the trials' means
};

/// How a rule sets its subjects' quantity against the others', and so what
/// its thresholds mean. Values are per environment, then averaged over the
/// environments that hold every objective the rule names.
enum class Comparison {
  kRatioInBand,        ///< subject / other for each subject (one other)
  kExcessInBand,       ///< subject / other - 1 (one subject, one other)
  kLargestEverywhere,  ///< subject above every other: in each environment, or on average
  kAtMost,             ///< subject <= other
  kBelow,              ///< subject < other
  kAbove,              ///< subject > other
  kSpreadAtMost,       ///< largest / smallest over every objective of the study
};

/// Time of a rule's quantity meaning "the trial's last second".
inline constexpr double kTrialEnd = std::numeric_limits<double>::infinity();

/// A size is "reproduced" within half to twice the excess the paper states
/// (python/hardware_comparison.py uses the same rule): for an excess e the
/// band is [e / 2, 2 e]; for a ratio r it is [1 + (r - 1) / 2, 1 + 2 (r - 1)].
struct Band {
  double min, max;
};
constexpr Band excess_band(double excess) { return {excess / 2, 2 * excess}; }
constexpr Band ratio_band(double ratio) { return {1 + (ratio - 1) / 2, 1 + 2 * (ratio - 1)}; }

/// One claim of the paper and the rule that judges it. Unused thresholds are NaN.
struct ClaimRule {
  const char* id;     ///< short name, printed in the claims table
  const char* claim;  ///< the paper's statement
  const char* paper;  ///< the paper's number, if any
  Quantity quantity;
  double at_s;  ///< for the *At quantities: the second (capped at the trial's end)
  std::vector<std::string> subjects, others;  ///< objectives; empty for kSpreadAtMost
  Comparison comparison;
  /// Reproduced when the measure lies in [reproduced_min, reproduced_max]
  /// (band comparisons) or is at most reproduced_max (kSpreadAtMost).
  double reproduced_min = std::numeric_limits<double>::quiet_NaN();
  double reproduced_max = std::numeric_limits<double>::quiet_NaN();
  /// Direction only when the measure exceeds this (band comparisons).
  double direction_above = std::numeric_limits<double>::quiet_NaN();
  const char* why;       ///< why this quantity and these thresholds
  const char* hardware;  ///< python/hardware_comparison.py's rule for the same claim, and why they differ
  /// Shown beside the measure in "ours", not judged: this quantity at the trial's end.
  std::optional<Quantity> beside = std::nullopt;
};

/// The rules report.md judges, in its order.
const std::vector<ClaimRule>& claim_rules();

/// One claim of the paper beside what the study measured.
struct ClaimCheck {
  std::string id;     ///< the rule's id
  std::string claim;  ///< the paper's statement
  std::string paper;  ///< the paper's number, if any
  std::string ours;   ///< our number(s)
  Verdict verdict = Verdict::kNotTestable;
};

/// Judges one rule on the groups of a study whose trials last duration_s;
/// kNotTestable when no environment holds the objectives it names.
ClaimCheck check_claim(const ClaimRule& rule, const std::vector<GroupStats>& groups, double duration_s);

/// check_claim for every rule of claim_rules(), in order.
std::vector<ClaimCheck> check_claims(const std::vector<GroupStats>& groups, double duration_s);

/// The rule's quantity, comparison, "reproduced if" and "direction if" in
/// words, with its thresholds and times (for trials of duration_s).
struct RuleText {
  std::string quantity, comparison, reproduced, direction;
};
RuleText describe(const ClaimRule& rule, double duration_s);

}  // namespace coexplore
