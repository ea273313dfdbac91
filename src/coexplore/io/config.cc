#include "coexplore/io/config.h"

#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <set>
#include <stdexcept>

namespace coexplore {

ScanOptions SensorConfig::scan_options(double distance_max) const {
  ScanOptions o;
  o.model = model;
  o.max_range = camera.max_range();
  o.update_distance = true;
  o.distance_max = distance_max;
  return o;
}

SensorConfig default_robot_sensor() { return SensorConfig{}; }
HumanSensorConfig default_human_sensor() { return HumanSensorConfig{}; }

HumanSensorConfig human_defaults_for(const SensorConfig& robot, HumanSensorConfig human) {
  human.model.p_min = robot.model.p_min;
  human.model.p_max = robot.model.p_max;
  return human;
}

GridConfig parse_grid_section(const YAML::Node& node, std::string_view section) {
  if (!node || node.IsNull()) {
    throw std::invalid_argument(fmt::format("section '{}' is missing (needs min, max, resolution)", section));
  }
  check_keys(node, section, {"min", "max", "resolution"});
  GridConfig g;
  for (const char* key : {"min", "max"}) {
    const YAML::Node v = yaml_child(node, key);
    if (v.IsNull()) throw std::invalid_argument(fmt::format("{}: missing (required)", yaml_key_path(section, key)));
    (std::string_view(key) == "min" ? g.min : g.max) = yaml_vector3(v, section, key);
  }
  g.resolution = get_positive(node, section, "resolution", g.resolution);
  for (int a = 0; a < 3; ++a) {
    if (!(g.min[a] < g.max[a])) {
      throw std::invalid_argument(fmt::format("{}: min {} must be below max {} on axis {}", section, g.min[a], g.max[a],
                                              "xyz"[a]));
    }
  }
  g.geometry();  // any remaining geometry check
  return g;
}

OccupancyModel parse_occupancy_section(const YAML::Node& node, std::string_view section, const OccupancyModel& defaults) {
  check_keys(node, section, {"p_hit", "p_miss", "p_min", "p_max"});
  OccupancyModel m = defaults;
  m.p_hit = get_or(node, section, "p_hit", m.p_hit);
  m.p_miss = get_or(node, section, "p_miss", m.p_miss);
  m.p_min = get_or(node, section, "p_min", m.p_min);
  m.p_max = get_or(node, section, "p_max", m.p_max);
  try {
    m.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", section, e.what()));
  }
  return m;
}

namespace {

DepthCamera parse_camera(const YAML::Node& cam, std::string_view section, const DepthCamera& defaults,
                         double min_range, double max_range, int downsample) {
  const std::string where = yaml_key_path(section, "camera");
  if (cam.IsNull()) {
    return DepthCamera(defaults.intrinsics(), min_range, max_range, downsample);
  }
  if (cam.IsScalar()) {
    const std::string model = cam.Scalar();
    if (model == "d455" || model == "D455") return DepthCamera::D455(max_range, downsample, min_range);
    throw std::invalid_argument(fmt::format("{}: unknown camera model '{}' (d455, or a map of intrinsics or fov){}",
                                            where, model, yaml_line(cam)));
  }
  check_keys(cam, where, {"width", "height", "fx", "fy", "cx", "cy", "hfov_deg", "vfov_deg"});
  const int width = get_required<int>(cam, where, "width");
  const int height = get_required<int>(cam, where, "height");
  const bool fov = bool(cam["hfov_deg"]) || bool(cam["vfov_deg"]);
  const bool intr = bool(cam["fx"]) || bool(cam["fy"]) || bool(cam["cx"]) || bool(cam["cy"]);
  if (fov == intr) {
    throw std::invalid_argument(fmt::format(
        "{}: give either fx, fy, cx, cy or hfov_deg, vfov_deg (not {}){}", where, fov ? "both" : "neither", yaml_line(cam)));
  }
  if (fov) {
    const double h = get_required<double>(cam, where, "hfov_deg");
    const double v = get_required<double>(cam, where, "vfov_deg");
    for (double a : {h, v}) {
      if (!(a > 0.0 && a < 180.0)) throw std::invalid_argument(fmt::format("{}: field of view {} deg not in (0, 180)", where, a));
    }
    return DepthCamera::FromFov(width, height, h * std::numbers::pi / 180.0, v * std::numbers::pi / 180.0, min_range,
                                max_range, downsample);
  }
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = get_required<double>(cam, where, "fx");
  k.fy = get_required<double>(cam, where, "fy");
  k.cx = get_required<double>(cam, where, "cx");
  k.cy = get_required<double>(cam, where, "cy");
  return DepthCamera(k, min_range, max_range, downsample);
}

}  // namespace

SensorConfig parse_sensor_section(const YAML::Node& node, std::string_view section, const SensorConfig& defaults,
                                  std::initializer_list<std::string_view> extra_keys) {
  std::set<std::string> allowed{"camera", "min_range", "max_range", "downsample", "occupancy", "no_return"};
  for (auto k : extra_keys) allowed.insert(std::string(k));
  check_keys(node, section, allowed);
  SensorConfig s = defaults;
  const double min_range = get_or(node, section, "min_range", defaults.camera.min_range());
  const double max_range = get_positive(node, section, "max_range", defaults.camera.max_range());
  const int downsample = get_or(node, section, "downsample", defaults.camera.downsample());
  if (!(min_range >= 0.0 && min_range < max_range)) {
    throw std::invalid_argument(fmt::format("{}: min_range {} must be in [0, max_range {})", section, min_range, max_range));
  }
  if (downsample < 1) throw std::invalid_argument(fmt::format("{}: must be >= 1, got {}", yaml_key_path(section, "downsample"), downsample));
  try {
    s.camera = parse_camera(yaml_child(node, "camera"), section, defaults.camera, min_range, max_range, downsample);
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    if (msg.rfind(std::string(section), 0) == 0) throw;
    throw std::invalid_argument(fmt::format("{}: {}", yaml_key_path(section, "camera"), msg));
  }
  const YAML::Node occ = yaml_child(node, "occupancy");
  s.model = parse_occupancy_section(occ, yaml_key_path(section, "occupancy"), defaults.model);
  const std::string nr = get_or<std::string>(node, section, "no_return",
                                             defaults.no_return == NoReturnPolicy::kIgnore ? "ignore" : "max_range");
  if (nr == "ignore") s.no_return = NoReturnPolicy::kIgnore;
  else if (nr == "max_range") s.no_return = NoReturnPolicy::kMaxRange;
  else throw std::invalid_argument(fmt::format("{}: must be ignore or max_range, got '{}'", yaml_key_path(section, "no_return"), nr));
  return s;
}

HumanSensorConfig parse_human_section(const YAML::Node& node, std::string_view section, const HumanSensorConfig& defaults) {
  HumanSensorConfig h;
  static_cast<SensorConfig&>(h) = parse_sensor_section(node, section, defaults, {"fov_fraction"});
  h.fov_fraction = get_or(node, section, "fov_fraction", defaults.fov_fraction);
  if (!(h.fov_fraction > 0.0 && h.fov_fraction <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("{}: must be in (0, 1], got {}", yaml_key_path(section, "fov_fraction"), h.fov_fraction));
  }
  return h;
}

MapConfig parse_map_config(ConfigFile& file) {
  return with_file_context(file.path(), [&] {
    MapConfig c;
    c.grid = parse_grid_section(file.section("grid"), "grid");
    c.robot = parse_sensor_section(file.section("robot"), "robot", default_robot_sensor());
    c.human = parse_human_section(file.section("human"), "human", human_defaults_for(c.robot));
    return c;
  });
}

MapConfig load_map_config(const std::filesystem::path& path) {
  ConfigFile file(path);
  MapConfig c = parse_map_config(file);
  file.finish();
  return c;
}

}  // namespace coexplore
