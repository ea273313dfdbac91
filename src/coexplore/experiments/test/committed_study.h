#pragma once
// A finished study read back from its aggregates (summary.json, curves.csv,
// study.json) rather than its trial folders, which docs/results does not keep:
// enough to judge the claims and write report.md again.

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "coexplore/experiments/aggregate.h"
#include "coexplore/experiments/study_plan.h"

namespace coexplore::testing {

struct CommittedStudy {
  StudyPlan plan;
  std::vector<GroupStats> groups;  ///< in summary.json's order
  size_t trials = 0;               ///< finished trials, summed over the groups
};

inline MeanStd mean_std_from_json(const nlohmann::json& j) {
  return {j.at("mean").get<double>(), j.at("std").get<double>(), j.at("n").get<size_t>()};
}

/// Reads dir/study.json, dir/summary.json and dir/curves.csv. The curves come
/// back at curves.csv's precision (4 decimals).
inline CommittedStudy read_committed_study(const std::filesystem::path& dir) {
  CommittedStudy s;
  s.plan = plan_from_json(nlohmann::json::parse(std::ifstream(dir / "study.json")).at("config"));
  const auto summary = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  std::map<std::pair<std::string, std::string>, size_t> where;
  for (const auto& j : summary.at("groups")) {
    GroupStats g;
    g.env = j.at("env");
    g.objective = j.at("objective");
    g.trials = j.at("trials");
    for (const auto& [sec, m] : j.at("roi_entropy_at_s").items()) g.roi_entropy_at[std::stoi(sec)] = mean_std_from_json(m);
    for (const auto& [sec, m] : j.at("map_entropy_at_s").items()) g.map_entropy_at[std::stoi(sec)] = mean_std_from_json(m);
    g.roi_entropy_initial = mean_std_from_json(j.at("roi_entropy_initial"));
    g.map_entropy_initial = mean_std_from_json(j.at("map_entropy_initial"));
    g.roi_half_time_s = mean_std_from_json(j.at("roi_half_time_s"));
    g.roi_halved = j.at("roi_halved_trials");
    g.map_entropy_reduction = mean_std_from_json(j.at("map_entropy_reduction_bits"));
    g.roi_entropy_reduction = mean_std_from_json(j.at("roi_entropy_reduction_bits"));
    g.plan_ms = mean_std_from_json(j.at("plan_ms"));
    g.time_in_roi_fraction = mean_std_from_json(j.at("time_in_roi_fraction"));
    g.early_occluded_distance_m = mean_std_from_json(j.at("early_occluded_distance_m"));
    g.distance_m = mean_std_from_json(j.at("distance_m"));
    g.collisions = j.at("collisions");
    s.trials += g.trials;
    where[{g.env, g.objective}] = s.groups.size();
    s.groups.push_back(std::move(g));
  }
  std::ifstream curves(dir / "curves.csv");
  if (!curves) throw std::runtime_error((dir / "curves.csv").string() + ": cannot be read");
  std::string line;
  std::getline(curves, line);  // header: env,objective,t,roi_mean,roi_std,map_mean,map_std
  while (std::getline(curves, line)) {
    std::stringstream row(line);
    std::string env, objective, field;
    std::getline(row, env, ',');
    std::getline(row, objective, ',');
    GroupStats& g = s.groups.at(where.at({env, objective}));
    for (auto* column : {&g.t, &g.roi_mean, &g.roi_std, &g.map_mean, &g.map_std}) {
      std::getline(row, field, ',');
      column->push_back(std::stod(field));
    }
  }
  return s;
}

/// The rows of the first markdown table after the line starting with
/// `header`, as cells (outer pipes and padding stripped).
inline std::vector<std::vector<std::string>> markdown_table(const std::string& text, const std::string& header) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(text);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside) {
      inside = line.rfind(header, 0) == 0;
      continue;
    }
    if (line.empty() || line[0] != '|') break;
    if (line.rfind("|---", 0) == 0) continue;
    std::vector<std::string> cells;
    std::stringstream cs(line.substr(1, line.size() - 2));
    std::string cell;
    while (std::getline(cs, cell, '|')) {
      const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    }
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace coexplore::testing
