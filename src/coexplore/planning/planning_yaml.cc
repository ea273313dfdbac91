#include "coexplore/planning/planning_yaml.h"

#include <yaml-cpp/yaml.h>

namespace coexplore {

PlannerConfig planner_config_from_yaml(const ConfigSection& s, std::string_view default_preset) {
  s.check_keys({"preset", "planning_rate_hz", "mapping_rate_hz", "min_informative_score", "when_uninformative",
                "primitives", "collision"});
  const std::string preset = s.one_of("preset", default_preset, {"paper_sim", "paper_hw"});
  PlannerConfig c = preset == "paper_hw" ? PlannerConfig::PaperHw() : PlannerConfig::PaperSim();
  c.planning_rate_hz = s.get("planning_rate_hz", c.planning_rate_hz);
  c.mapping_rate_hz = s.get("mapping_rate_hz", c.mapping_rate_hz);
  c.min_informative_score = s.get("min_informative_score", c.min_informative_score);
  c.when_uninformative = s.choice("when_uninformative", c.when_uninformative,
                                  {{"straight", UninformativePolicy::kStraight},
                                   {"turn", UninformativePolicy::kTurn},
                                   {"toward_roi", UninformativePolicy::kTowardRoi},
                                   {"argmax", UninformativePolicy::kArgmax}});

  const ConfigSection p = s.child("primitives");
  p.check_keys({"v_max", "yaw_rates", "vertical_speeds", "duration", "blend_time", "sample_step", "turn_yaw_rate"});
  PrimitiveLibraryConfig& l = c.primitives;
  l.v_max = p.get("v_max", l.v_max);
  l.yaw_rates = p.get("yaw_rates", l.yaw_rates);
  l.vertical_speeds = p.get("vertical_speeds", l.vertical_speeds);
  l.duration = p.get("duration", l.duration);
  l.blend_time = p.get("blend_time", l.blend_time);
  l.sample_step = p.get("sample_step", l.sample_step);
  l.turn_yaw_rate = p.get("turn_yaw_rate", l.turn_yaw_rate);
  p.checked([&] { l.validate(); });

  const ConfigSection k = s.child("collision");
  k.check_keys({"robot_radius", "safety_margin", "unknown", "start_footprint_free"});
  c.collision.robot_radius = k.get("robot_radius", c.collision.robot_radius);
  c.collision.safety_margin = k.get("safety_margin", c.collision.safety_margin);
  c.collision.start_footprint_free = k.get("start_footprint_free", c.collision.start_footprint_free);
  c.collision.unknown =
      k.choice("unknown", c.collision.unknown, {{"blocked", UnknownPolicy::kBlocked}, {"free", UnknownPolicy::kFree}});
  k.checked([&] { c.collision.validate(); });
  s.checked([&] { c.validate(); });
  return c;
}

PlannerConfig planner_config_from_yaml_string(const std::string& document) {
  ConfigFile file = ConfigFile::from_string(document);
  const ConfigSection section = file.section("planning");
  if (!file.has("planning")) section.require_present();  // `planning:` left empty means the defaults
  return planner_config_from_yaml(section);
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
        : c.when_uninformative == UninformativePolicy::kArgmax ? "argmax"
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
