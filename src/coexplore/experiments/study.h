#pragma once
// The study as a whole: run (resumable, sharded), merge shards, and turn the
// finished trials into trials.csv, summary.json and report.md. The figures are
// the command line's job (cli/figures.h): no library runs Python.

#include <filesystem>
#include <string>
#include <vector>

#include "coexplore/experiments/study_config.h"
#include "coexplore/experiments/study_runner.h"

namespace coexplore {

/// Runs the study's (shard of) trials into `dir`, then finalises it.
StudyRunReport run_study(const StudyConfig& config, const std::filesystem::path& dir,
                         const StudyRunOptions& options);

/// Copies the finished trials of several study folders (shards of one study:
/// same fingerprint, else std::invalid_argument) into `out`, then finalises it.
void merge_studies(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out);

/// Aggregates the finished trials in `dir`, writes trials.csv, curves.csv,
/// summary.json and report.md.
void finalize_study(const std::filesystem::path& dir, const StudyPlan& plan, const std::string& note = "");

/// The study plan and resolved config recorded in dir/study.json.
nlohmann::json read_study_record(const std::filesystem::path& dir);

}  // namespace coexplore
