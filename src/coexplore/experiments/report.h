#pragma once
// report.md: the paper's claims judged by the rules of claims.h (and the rules
// themselves), per-environment tables, planning times and the figures.

#include <filesystem>
#include <string>
#include <vector>

#include "coexplore/experiments/aggregate.h"
#include "coexplore/experiments/claims.h"

namespace coexplore {

/// Writes dir/report.md: the claims beside our numbers, the rules that judged
/// them (claim_rules()), per-environment tables, planning times (the paper's
/// Table II) and links to the figures.
void write_report(const std::filesystem::path& dir, const StudyPlan& plan, const std::vector<GroupStats>& groups,
                  const std::vector<ClaimCheck>& claims, size_t trials_found, const std::string& note);

}  // namespace coexplore
