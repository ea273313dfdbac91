#pragma once
// The paper's claims (method.md section 6) checked against a study's numbers,
// and report.md, which puts them side by side with the figures.

#include <filesystem>
#include <string>
#include <vector>

#include "coexplore/experiments/aggregate.h"

namespace coexplore {

enum class Verdict { kReproduced, kDirectionOnly, kNotReproduced, kNotTestable };
const char* to_string(Verdict v);

/// One claim of the paper beside what the study measured.
struct ClaimCheck {
  std::string claim;  ///< the paper's statement
  std::string paper;  ///< the paper's number, if any
  std::string ours;   ///< our number(s)
  Verdict verdict = Verdict::kNotTestable;
  std::string rule;   ///< how the verdict is decided
};

/// Evaluates every claim that the study's environments and objectives allow.
std::vector<ClaimCheck> check_claims(const std::vector<GroupStats>& groups, double duration_s);

/// Writes dir/report.md: claims, per-environment tables, planning times (the
/// paper's Table II) and links to the figures.
void write_report(const std::filesystem::path& dir, const StudyPlan& plan, const std::vector<GroupStats>& groups,
                  const std::vector<ClaimCheck>& claims, size_t trials_found, const std::string& note);

}  // namespace coexplore
