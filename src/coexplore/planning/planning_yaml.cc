#include "coexplore/planning/planning_yaml.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <initializer_list>
#include <stdexcept>
#include <string_view>

namespace coexplore {

namespace {

void require_map(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap()) throw std::invalid_argument(fmt::format("{} must be a mapping", where));
}

void check_keys(const YAML::Node& n, const std::string& where,
                std::initializer_list<std::string_view> allowed) {
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (std::string_view a : allowed) ok = ok || key == a;
    if (!ok)
      throw std::invalid_argument(
          fmt::format("unknown key '{}.{}' (allowed: {})", where, key, fmt::join(allowed, ", ")));
  }
}

template <class T>
void read(const YAML::Node& n, const char* key, const std::string& where, T& out) {
  const YAML::Node v = n[key];
  if (!v) return;
  try {
    out = v.as<T>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(fmt::format("{}.{}: cannot read '{}' as the expected type", where,
                                            key, YAML::Dump(v)));
  }
}

}  // namespace

PlannerConfig planner_config_from_yaml(const YAML::Node& section) {
  const std::string where = "planning";
  if (!section || section.IsNull()) return PlannerConfig::PaperSim();
  require_map(section, where);
  check_keys(section, where,
             {"preset", "planning_rate_hz", "mapping_rate_hz", "min_informative_score", "when_uninformative",
              "primitives", "collision"});
  PlannerConfig c = PlannerConfig::PaperSim();
  if (section["preset"]) {
    std::string preset;
    read(section, "preset", where, preset);
    if (preset == "paper_sim") c = PlannerConfig::PaperSim();
    else if (preset == "paper_hw") c = PlannerConfig::PaperHw();
    else
      throw std::invalid_argument(
          fmt::format("planning.preset: unknown preset '{}' (expected paper_sim or paper_hw)", preset));
  }
  read(section, "planning_rate_hz", where, c.planning_rate_hz);
  read(section, "mapping_rate_hz", where, c.mapping_rate_hz);
  read(section, "min_informative_score", where, c.min_informative_score);
  if (section["when_uninformative"]) {
    std::string policy;
    read(section, "when_uninformative", where, policy);
    if (policy == "straight") c.when_uninformative = UninformativePolicy::kStraight;
    else if (policy == "turn") c.when_uninformative = UninformativePolicy::kTurn;
    else if (policy == "toward_roi") c.when_uninformative = UninformativePolicy::kTowardRoi;
    else
      throw std::invalid_argument(fmt::format(
          "planning.when_uninformative: unknown policy '{}' (expected straight, turn or toward_roi)", policy));
  }
  if (const YAML::Node p = section["primitives"]) {
    const std::string w = where + ".primitives";
    require_map(p, w);
    check_keys(p, w, {"v_max", "yaw_rates", "vertical_speeds", "duration", "blend_time",
                      "sample_step", "turn_yaw_rate"});
    PrimitiveLibraryConfig& l = c.primitives;
    read(p, "v_max", w, l.v_max);
    read(p, "yaw_rates", w, l.yaw_rates);
    read(p, "vertical_speeds", w, l.vertical_speeds);
    read(p, "duration", w, l.duration);
    read(p, "blend_time", w, l.blend_time);
    read(p, "sample_step", w, l.sample_step);
    read(p, "turn_yaw_rate", w, l.turn_yaw_rate);
  }
  if (const YAML::Node k = section["collision"]) {
    const std::string w = where + ".collision";
    require_map(k, w);
    check_keys(k, w, {"robot_radius", "safety_margin", "unknown", "start_footprint_free"});
    read(k, "robot_radius", w, c.collision.robot_radius);
    read(k, "safety_margin", w, c.collision.safety_margin);
    read(k, "start_footprint_free", w, c.collision.start_footprint_free);
    if (k["unknown"]) {
      std::string u;
      read(k, "unknown", w, u);
      if (u == "blocked") c.collision.unknown = UnknownPolicy::kBlocked;
      else if (u == "free") c.collision.unknown = UnknownPolicy::kFree;
      else
        throw std::invalid_argument(
            fmt::format("planning.collision.unknown must be 'blocked' or 'free', got '{}'", u));
    }
  }
  c.validate();
  return c;
}

PlannerConfig planner_config_from_yaml_string(const std::string& document) {
  YAML::Node root;
  try {
    root = YAML::Load(document);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(fmt::format("planning config: invalid YAML: {}", e.what()));
  }
  if (!root.IsMap() || !root["planning"])
    throw std::invalid_argument("planning config: no top-level 'planning' section");
  return planner_config_from_yaml(root["planning"]);
}

std::string planner_config_to_yaml(const PlannerConfig& c) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "planning_rate_hz" << YAML::Value << c.planning_rate_hz;
  e << YAML::Key << "mapping_rate_hz" << YAML::Value << c.mapping_rate_hz;
  e << YAML::Key << "min_informative_score" << YAML::Value << c.min_informative_score;
  e << YAML::Key << "when_uninformative" << YAML::Value
    << (c.when_uninformative == UninformativePolicy::kStraight ? "straight"
        : c.when_uninformative == UninformativePolicy::kTurn   ? "turn"
                                                                : "toward_roi");
  e << YAML::Key << "primitives" << YAML::Value << YAML::BeginMap;
  const PrimitiveLibraryConfig& l = c.primitives;
  e << YAML::Key << "v_max" << YAML::Value << l.v_max;
  e << YAML::Key << "yaw_rates" << YAML::Value << YAML::Flow << l.yaw_rates;
  e << YAML::Key << "vertical_speeds" << YAML::Value << YAML::Flow << l.vertical_speeds;
  e << YAML::Key << "duration" << YAML::Value << l.duration;
  e << YAML::Key << "blend_time" << YAML::Value << l.blend_time;
  e << YAML::Key << "sample_step" << YAML::Value << l.sample_step;
  e << YAML::Key << "turn_yaw_rate" << YAML::Value << l.turn_yaw_rate;
  e << YAML::EndMap;
  e << YAML::Key << "collision" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "robot_radius" << YAML::Value << c.collision.robot_radius;
  e << YAML::Key << "safety_margin" << YAML::Value << c.collision.safety_margin;
  e << YAML::Key << "unknown" << YAML::Value
    << (c.collision.unknown == UnknownPolicy::kBlocked ? "blocked" : "free");
  e << YAML::Key << "start_footprint_free" << YAML::Value << c.collision.start_footprint_free;
  e << YAML::EndMap;
  e << YAML::EndMap;
  return e.c_str();
}

}  // namespace coexplore
