#include "coexplore/io/config.h"

#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <stdexcept>
#include <vector>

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

GridConfig parse_grid_section(const ConfigSection& s) {
  if (!s.present()) s.fail("missing (required: min, max and optionally resolution)");
  s.check_keys({"min", "max", "resolution"});
  GridConfig g;
  g.min = s.vector3("min");
  g.max = s.vector3("max");
  g.resolution = s.positive("resolution", g.resolution);
  for (int a = 0; a < 3; ++a) {
    if (!(g.min[a] < g.max[a])) {
      s.fail(fmt::format("min {} must be below max {} on axis {}", g.min[a], g.max[a], "xyz"[a]));
    }
  }
  s.checked([&] { g.geometry(); });  // any remaining geometry check
  return g;
}

OccupancyModel parse_occupancy_section(const ConfigSection& s, const OccupancyModel& defaults) {
  s.check_keys({"p_hit", "p_miss", "p_min", "p_max"});
  OccupancyModel m = defaults;
  m.p_hit = s.get("p_hit", m.p_hit);
  m.p_miss = s.get("p_miss", m.p_miss);
  m.p_min = s.get("p_min", m.p_min);
  m.p_max = s.get("p_max", m.p_max);
  s.checked([&] { m.validate(); });
  return m;
}

namespace {

// The camera given as a model name, a map of intrinsics or a map of fields of
// view; absent: the defaults' intrinsics with the section's ranges.
DepthCamera parse_camera(const ConfigSection& cam, const DepthCamera& defaults, double min_range, double max_range,
                         int downsample) {
  if (!cam.present()) return DepthCamera(defaults.intrinsics(), min_range, max_range, downsample);
  if (cam.node().IsScalar()) {
    const std::string model = cam.as<std::string>();
    if (model == "d455" || model == "D455") return DepthCamera::D455(max_range, downsample, min_range);
    cam.fail(fmt::format("unknown camera model '{}' (d455, or a map of intrinsics or fov)", model));
  }
  if (!cam.node().IsMap()) cam.fail("expected a camera model (d455) or a map of intrinsics or fov");
  cam.check_keys({"width", "height", "fx", "fy", "cx", "cy", "hfov_deg", "vfov_deg"});
  const int width = cam.required<int>("width");
  const int height = cam.required<int>("height");
  const bool fov = cam.has("hfov_deg") || cam.has("vfov_deg");
  const bool intr = cam.has("fx") || cam.has("fy") || cam.has("cx") || cam.has("cy");
  if (fov == intr) {
    cam.fail(fmt::format("give either fx, fy, cx, cy or hfov_deg, vfov_deg (not {})", fov ? "both" : "neither"));
  }
  if (fov) {
    double deg[2];
    for (int i = 0; i < 2; ++i) {
      const char* key = i == 0 ? "hfov_deg" : "vfov_deg";
      deg[i] = cam.required<double>(key);
      if (!(deg[i] > 0.0 && deg[i] < 180.0)) cam.fail(key, fmt::format("field of view {} deg not in (0, 180)", deg[i]));
    }
    return DepthCamera::FromFov(width, height, deg[0] * std::numbers::pi / 180.0, deg[1] * std::numbers::pi / 180.0,
                                min_range, max_range, downsample);
  }
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = cam.required<double>("fx");
  k.fy = cam.required<double>("fy");
  k.cx = cam.required<double>("cx");
  k.cy = cam.required<double>("cy");
  return DepthCamera(k, min_range, max_range, downsample);
}

}  // namespace

SensorConfig parse_sensor_section(const ConfigSection& s, const SensorConfig& defaults,
                                  std::initializer_list<std::string_view> extra_keys) {
  std::vector<std::string_view> allowed{"camera", "min_range", "max_range", "downsample", "occupancy", "no_return"};
  allowed.insert(allowed.end(), extra_keys);
  s.check_keys(allowed);
  SensorConfig out = defaults;
  const double min_range = s.get("min_range", defaults.camera.min_range());
  const double max_range = s.positive("max_range", defaults.camera.max_range());
  const int downsample = s.get("downsample", defaults.camera.downsample());
  if (!(min_range >= 0.0 && min_range < max_range)) {
    s.fail("min_range", fmt::format("must be in [0, max_range) = [0, {}), got {}", max_range, min_range));
  }
  if (downsample < 1) s.fail("downsample", fmt::format("must be >= 1, got {}", downsample));
  const ConfigSection cam = s.child("camera");
  out.camera = cam.checked([&] { return parse_camera(cam, defaults.camera, min_range, max_range, downsample); });
  out.model = parse_occupancy_section(s.child("occupancy"), defaults.model);
  out.no_return = s.choice("no_return", defaults.no_return,
                           {{"ignore", NoReturnPolicy::kIgnore}, {"max_range", NoReturnPolicy::kMaxRange}});
  return out;
}

double HumanSensorConfig::fov_fraction_per_side() const {
  return fov_fraction_of_area ? std::sqrt(fov_fraction) : fov_fraction;
}

HumanSensorConfig parse_human_section(const ConfigSection& s, const HumanSensorConfig& defaults) {
  HumanSensorConfig h;
  static_cast<SensorConfig&>(h) = parse_sensor_section(s, defaults, {"fov_fraction", "fov_fraction_of"});
  h.fov_fraction = s.get("fov_fraction", defaults.fov_fraction);
  h.fov_fraction_of_area =
      s.choice("fov_fraction_of", defaults.fov_fraction_of_area, {{"sides", false}, {"area", true}});
  if (!(h.fov_fraction > 0.0 && h.fov_fraction <= 1.0)) {
    s.fail("fov_fraction", fmt::format("must be in (0, 1], got {}", h.fov_fraction));
  }
  return h;
}

MapConfig parse_map_config(ConfigFile& file) {
  MapConfig c;
  c.grid = parse_grid_section(file.section("grid"));
  c.robot = parse_sensor_section(file.section("robot"), default_robot_sensor());
  c.human = parse_human_section(file.section("human"), human_defaults_for(c.robot));
  return c;
}

MapConfig load_map_config(const std::filesystem::path& path) { return load_config_file(path, parse_map_config); }

}  // namespace coexplore
