#include "coexplore/experiments/study_plan.h"

#include <fmt/format.h>
#include <set>
#include <stdexcept>

namespace coexplore {

std::string TrialKey::relative_dir() const { return fmt::format("{}/{}/seed_{:03d}", env, objective, seed); }

void StudyPlan::validate() const {
  auto check = [](const std::vector<std::string>& v, const char* what) {
    if (v.empty()) throw std::invalid_argument(fmt::format("study lists no {}", what));
    std::set<std::string> seen;
    for (const auto& s : v) {
      if (s.empty() || s.find('/') != std::string::npos) {
        throw std::invalid_argument(fmt::format("bad {} name '{}'", what, s));
      }
      if (!seen.insert(s).second) throw std::invalid_argument(fmt::format("{} '{}' listed twice", what, s));
    }
  };
  check(environments, "environments");
  check(objectives, "objectives");
  if (seeds < 1) throw std::invalid_argument(fmt::format("study seeds must be >= 1, got {}", seeds));
  if (!(duration_s > 0)) {
    throw std::invalid_argument(fmt::format("study duration_s must be positive, got {}", duration_s));
  }
}

std::vector<TrialKey> StudyPlan::trials() const {
  std::vector<TrialKey> out;
  for (const auto& e : environments)
    for (const auto& o : objectives)
      for (int s = 0; s < seeds; ++s) out.push_back({e, o, first_seed + static_cast<uint64_t>(s)});
  return out;
}

nlohmann::json to_json(const StudyPlan& p) {
  return {{"environments", p.environments}, {"objectives", p.objectives}, {"first_seed", p.first_seed},
          {"seeds", p.seeds}, {"duration_s", p.duration_s}};
}

StudyPlan plan_from_json(const nlohmann::json& j) {
  StudyPlan p;
  try {
    p.environments = j.at("environments").get<std::vector<std::string>>();
    p.objectives = j.at("objectives").get<std::vector<std::string>>();
    p.first_seed = j.at("first_seed").get<uint64_t>();
    p.seeds = j.at("seeds").get<int>();
    p.duration_s = j.at("duration_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(fmt::format("study record lacks a valid plan: {}", e.what()));
  }
  p.validate();
  return p;
}

Shard Shard::Parse(const std::string& spec) {
  Shard s;
  size_t used_k = 0, used_n = 0;
  const auto slash = spec.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    s.index = std::stoi(spec.substr(0, slash), &used_k);
    s.count = std::stoi(spec.substr(slash + 1), &used_n);
  } catch (const std::exception&) {
    throw std::invalid_argument(fmt::format("shard must be K/N, got '{}'", spec));
  }
  if (used_k != slash || used_n != spec.size() - slash - 1 || s.count < 1 || s.index < 1 ||
      s.index > s.count) {
    throw std::invalid_argument(fmt::format("shard must be K/N with 1 <= K <= N, got '{}'", spec));
  }
  return s;
}

}  // namespace coexplore
