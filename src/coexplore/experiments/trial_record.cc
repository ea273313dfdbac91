#include "coexplore/experiments/trial_record.h"

#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace coexplore {

nlohmann::json to_json(const TrialSummary& s) {
  nlohmann::json j = s.extra;
  j["env"] = s.env;
  j["objective"] = s.objective;
  j["seed"] = s.seed;
  j["duration_s"] = s.duration_s;
  j["collisions"] = s.collisions;
  j["roi_entropy_initial"] = s.roi_entropy_initial;
  j["roi_entropy_final"] = s.roi_entropy_final;
  j["map_entropy_initial"] = s.map_entropy_initial;
  j["map_entropy_final"] = s.map_entropy_final;
  j["plan_ms_mean"] = s.plan_ms_mean;
  j["plan_ms_std"] = s.plan_ms_std;
  j["distance_m"] = s.distance_m;
  j["time_in_roi_fraction"] = s.time_in_roi_fraction;
  j["roi_half_time_s"] = s.roi_half_time_s;
  j["early_occluded_distance_m"] = s.early_occluded_distance_m;
  j["fallbacks"] = s.fallbacks;
  j["wall_s"] = s.wall_s;
  j["fingerprint"] = s.fingerprint;
  return j;
}

TrialSummary summary_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("trial summary is not a JSON object");
  TrialSummary s;
  auto get = [&](const char* key, auto& field) {
    if (!j.contains(key)) throw std::invalid_argument(fmt::format("trial summary lacks '{}'", key));
    try {
      j.at(key).get_to(field);
    } catch (const nlohmann::json::exception&) {
      throw std::invalid_argument(fmt::format("trial summary key '{}' has the wrong type", key));
    }
  };
  get("env", s.env);
  get("objective", s.objective);
  get("seed", s.seed);
  get("duration_s", s.duration_s);
  get("collisions", s.collisions);
  get("roi_entropy_initial", s.roi_entropy_initial);
  get("roi_entropy_final", s.roi_entropy_final);
  get("map_entropy_initial", s.map_entropy_initial);
  get("map_entropy_final", s.map_entropy_final);
  get("plan_ms_mean", s.plan_ms_mean);
  get("plan_ms_std", s.plan_ms_std);
  get("distance_m", s.distance_m);
  get("time_in_roi_fraction", s.time_in_roi_fraction);
  get("roi_half_time_s", s.roi_half_time_s);
  get("early_occluded_distance_m", s.early_occluded_distance_m);
  get("fallbacks", s.fallbacks);
  get("wall_s", s.wall_s);
  get("fingerprint", s.fingerprint);
  static const char* kKnown[] = {"env", "objective", "seed", "duration_s", "collisions",
                                 "roi_entropy_initial", "roi_entropy_final", "map_entropy_initial",
                                 "map_entropy_final", "plan_ms_mean", "plan_ms_std", "distance_m",
                                 "time_in_roi_fraction", "roi_half_time_s", "early_occluded_distance_m",
                                 "fallbacks", "wall_s", "fingerprint"};
  s.extra = j;
  for (const char* k : kKnown) s.extra.erase(k);
  return s;
}

std::string timeseries_csv(const std::vector<TimeSeriesRow>& rows) {
  std::string out = std::string(kTimeSeriesHeader) + "\n";
  for (const auto& r : rows) {
    out += fmt::format("{},{:.6f},{:.6f},{:.4f},{:.4f},{:.4f},{:.5f},{:.4f}\n", r.t, r.roi_entropy,
                       r.map_entropy, r.x, r.y, r.z, r.yaw, r.plan_ms);
  }
  return out;
}

std::string plans_csv(const std::vector<PlanRow>& rows) {
  std::string out = std::string(kPlansHeader) + "\n";
  for (const auto& r : rows) {
    out += fmt::format("{},{},{},{},{},{},{},{:.9g},{:.4f}\n", r.t, r.x, r.y, r.z, r.yaw,
                       r.chosen, r.outcome, r.score, r.plan_ms);
  }
  return out;
}

std::vector<TimeSeriesRow> read_timeseries_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot open {}", path.string()));
  std::string line;
  if (!std::getline(in, line) || line != kTimeSeriesHeader) {
    throw std::runtime_error(fmt::format("{}: header is not '{}'", path.string(), kTimeSeriesHeader));
  }
  std::vector<TimeSeriesRow> rows;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    TimeSeriesRow r;
    char c[7];
    std::istringstream ss(line);
    ss >> r.t >> c[0] >> r.roi_entropy >> c[1] >> r.map_entropy >> c[2] >> r.x >> c[3] >> r.y >> c[4] >>
        r.z >> c[5] >> r.yaw >> c[6] >> r.plan_ms;
    if (!ss || std::string(c, 7) != ",,,,,,,") {
      throw std::runtime_error(fmt::format("{}:{}: malformed row", path.string(), n));
    }
    rows.push_back(r);
  }
  return rows;
}

std::optional<TrialSummary> read_finished_trial(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return std::nullopt;
  try {
    return summary_from_json(nlohmann::json::parse(in));
  } catch (const std::exception&) {
    return std::nullopt;  // never half-written (atomic), but be safe: re-run it
  }
}

}  // namespace coexplore
