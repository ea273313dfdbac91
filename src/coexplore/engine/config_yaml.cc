#include "coexplore/engine/config_yaml.h"

#include <cmath>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "coexplore/planning/planning_yaml.h"

namespace coexplore {
namespace {

// The shortest text that reads back as exactly v (0.3, not 0.29999999999999999).
std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{}", v);
}

void emit_number(YAML::Emitter& e, const char* key, double v) { e << YAML::Key << key << YAML::Value << number(v); }

void emit_vector(YAML::Emitter& e, const char* key, const Eigen::Vector3d& v) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << number(v.x()) << number(v.y())
    << number(v.z()) << YAML::EndSeq;
}

void emit_sensor(YAML::Emitter& e, const SensorConfig& s, const HumanSensorConfig* human) {
  const Intrinsics& k = s.camera.intrinsics();
  e << YAML::BeginMap;
  e << YAML::Key << "camera" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "width" << YAML::Value << k.width << YAML::Key << "height" << YAML::Value << k.height;
  emit_number(e, "fx", k.fx);
  emit_number(e, "fy", k.fy);
  emit_number(e, "cx", k.cx);
  emit_number(e, "cy", k.cy);
  e << YAML::EndMap;
  emit_number(e, "min_range", s.camera.min_range());
  emit_number(e, "max_range", s.camera.max_range());
  e << YAML::Key << "downsample" << YAML::Value << s.camera.downsample();
  e << YAML::Key << "occupancy" << YAML::Value << YAML::Flow << YAML::BeginMap;
  emit_number(e, "p_hit", s.model.p_hit);
  emit_number(e, "p_miss", s.model.p_miss);
  emit_number(e, "p_min", s.model.p_min);
  emit_number(e, "p_max", s.model.p_max);
  e << YAML::EndMap;
  e << YAML::Key << "no_return" << YAML::Value
    << (s.no_return == NoReturnPolicy::kMaxRange ? "max_range" : "ignore");
  if (human) {
    emit_number(e, "fov_fraction", human->fov_fraction);
    e << YAML::Key << "fov_fraction_of" << YAML::Value << (human->fov_fraction_of_area ? "area" : "sides");
  }
  e << YAML::EndMap;
}

}  // namespace

std::string explorer_config_yaml(const ExplorerConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "grid" << YAML::Value << YAML::BeginMap;
  emit_vector(e, "min", c.map.grid.min);
  emit_vector(e, "max", c.map.grid.max);
  emit_number(e, "resolution", c.map.grid.resolution);
  e << YAML::EndMap;
  e << YAML::Key << "robot" << YAML::Value;
  emit_sensor(e, c.map.robot, nullptr);
  e << YAML::Key << "human" << YAML::Value;
  emit_sensor(e, c.map.human, &c.map.human);
  const ObjectiveParams& o = c.objective;
  e << YAML::Key << "objective" << YAML::Value << YAML::BeginMap;
  emit_number(e, "alpha_roi", o.alpha_roi);
  emit_number(e, "alpha_pa", o.alpha_pa);
  emit_number(e, "range_sigma", o.range_sigma);
  emit_number(e, "csqmi_band_sigmas", o.csqmi_band_sigmas);
  emit_number(e, "ray_spacing", o.ray_spacing);
  emit_number(e, "max_range", o.max_range);
  e << YAML::Key << "planar_beams" << YAML::Value << o.planar_beams;
  e << YAML::Key << "clamped_cells_certain" << YAML::Value << o.clamped_cells_certain;
  e << YAML::Key << "oavi_sum" << YAML::Value << (o.oavi_distinct_cells ? "distinct_cells" : "per_ray");
  e << YAML::EndMap;
  e << YAML::Key << "planning" << YAML::Value << YAML::Load(planner_config_to_yaml(c.planner));
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace coexplore
