#pragma once
// Which trials a study runs, in a fixed order, and how a shard picks its slice.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace coexplore {

/// One trial of a study.
struct TrialKey {
  std::string env;
  std::string objective;
  uint64_t seed = 0;
  /// "env/objective/seed_007": the trial's folder under DIR/trials.
  std::string relative_dir() const;
  bool operator==(const TrialKey&) const = default;
};

/// The study's grid of trials: environments x objectives x seeds.
struct StudyPlan {
  std::vector<std::string> environments;
  std::vector<std::string> objectives;
  uint64_t first_seed = 0;
  int seeds = 1;
  double duration_s = 600.0;

  /// Throws std::invalid_argument for empty lists, repeated names, a seed
  /// count < 1 or a non-positive duration.
  void validate() const;
  /// Every trial, environment-major, then objective, then seed.
  std::vector<TrialKey> trials() const;
};

/// The plan as JSON (environments, objectives, first_seed, seeds, duration_s),
/// and back; plan_from_json throws std::invalid_argument naming a missing key.
nlohmann::json to_json(const StudyPlan& plan);
StudyPlan plan_from_json(const nlohmann::json& j);

/// Shard K of N (1-based): trials whose index i (in StudyPlan::trials order)
/// satisfies i % N == K - 1.
struct Shard {
  int index = 1;
  int count = 1;
  /// Parses "K/N"; throws std::invalid_argument unless 1 <= K <= N.
  static Shard Parse(const std::string& spec);
  bool contains(size_t trial_index) const { return trial_index % count == static_cast<size_t>(index - 1); }
};

}  // namespace coexplore
