#pragma once
// Runs a study's trials in parallel, resumably: a trial is finished once its
// summary.json exists (written last, atomically), so a study killed at any
// moment continues where it stopped and never re-runs a finished trial.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "coexplore/experiments/study_plan.h"
#include "coexplore/experiments/trial_record.h"

namespace coexplore {

/// Runs one trial, writing its files into `dir` (which exists), and returns its
/// summary; the runner then writes dir/summary.json.
using TrialFunction = std::function<TrialSummary(const TrialKey& key, const std::filesystem::path& dir)>;

struct StudyRunOptions {
  int jobs = 0;  ///< parallel trials; 0 = one per core
  Shard shard;
  bool progress = true;  ///< log trials done, elapsed and ETA
};

struct StudyRunReport {
  size_t in_slice = 0;      ///< trials of this shard
  size_t already_done = 0;  ///< found finished and skipped
  size_t ran = 0;
  double wall_s = 0;
};

/// A stable 64-bit hash (FNV-1a) of a string, as 16 hex digits.
std::string fingerprint_of(const std::string& text);

/// Makes `dir` hold the study described by `config` (a JSON document of the
/// resolved configuration): writes dir/study.json when absent; throws
/// std::invalid_argument when it holds a different study, touching nothing.
/// Returns the fingerprint.
std::string claim_study_dir(const std::filesystem::path& dir, const nlohmann::json& config);

/// Runs the unfinished trials of the shard. Trials run independently, each on
/// one thread, so results do not depend on `jobs`. If trials fail the others
/// still finish, then std::runtime_error names the first failure.
StudyRunReport run_study_trials(const std::filesystem::path& dir, const StudyPlan& plan,
                                const std::string& fingerprint, const StudyRunOptions& options,
                                const TrialFunction& run_trial);

}  // namespace coexplore
