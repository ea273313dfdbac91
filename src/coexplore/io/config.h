#pragma once
// The map settings of a config file: the grid and the human and robot sensors.
// Defaults follow Table I of the paper (simulation) and METHOD.md §1.2 and §10.
//
//   grid:   {min: [x, y, z], max: [x, y, z], resolution: 0.3}
//   robot:                       # every key optional
//     camera: d455               # or {width, height, fx, fy, cx, cy}
//                                # or {width, height, hfov_deg, vfov_deg}
//     min_range: 0.1
//     max_range: 5.0
//     downsample: 2
//     occupancy: {p_hit: 0.7, p_miss: 0.4, p_min: 0.1192, p_max: 0.971}
//     no_return: ignore          # or max_range (zero-depth pixels clear free space)
//   human:                       # the same keys, plus
//     fov_fraction: 0.4          # central fraction of the image marking the ROI
//
// Later layers add their own top-level sections and read them through
// base/config_file.h on the same ConfigFile.

#include <filesystem>
#include <initializer_list>
#include <string_view>

#include "coexplore/base/config_file.h"
#include "coexplore/map/grid_geometry.h"
#include "coexplore/map/occupancy_model.h"
#include "coexplore/map/scan_integrator.h"
#include "coexplore/sensor/depth_camera.h"

namespace coexplore {

/// The grid box and resolution; geometry() validates them.
struct GridConfig {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  double resolution = 0.3;
  GridGeometry geometry() const { return GridGeometry(min, max, resolution); }
};

/// One depth sensor: camera model, inverse sensor model, no-return handling.
struct SensorConfig {
  DepthCamera camera = DepthCamera::D455(5.0, 2);
  OccupancyModel model;
  NoReturnPolicy no_return = NoReturnPolicy::kIgnore;

  /// The integrator options for this sensor's scans; `distance_max` is eq. 1's
  /// d_max (the robot's max range).
  ScanOptions scan_options(double distance_max) const;
};

/// The human's head-mounted camera, plus the share of its view marking the ROI.
struct HumanSensorConfig : SensorConfig {
  double fov_fraction = 0.4;
  /// Whether fov_fraction is a share of the image's area (true: the central
  /// sqrt(p) of the width and of the height) or of each side (false, the
  /// default; p = 0.4 keeps 16% of the area). The paper says only "FoV percentage".
  bool fov_fraction_of_area = false;
  HumanSensorConfig() { camera = DepthCamera::D455(10.0, 4); }
  /// The central fraction of the width (and of the height) that marks the ROI.
  double fov_fraction_per_side() const;
};

struct MapConfig {
  GridConfig grid;
  SensorConfig robot;
  HumanSensorConfig human;
};

/// Table I defaults: robot D455 at 5 m, 2x downsampling; human D455 at 10 m, 4x, 40%.
SensorConfig default_robot_sensor();
HumanSensorConfig default_human_sensor();
/// `human` (the Table I human by default) with the robot's clamping bounds:
/// the map has one clamping range, the robot's, so an absent human bound follows it.
HumanSensorConfig human_defaults_for(const SensorConfig& robot, HumanSensorConfig human = default_human_sensor());

/// Parses the `grid` section (required): min and max required, resolution
/// defaults to 0.3. Throws a ConfigError naming the key (also for min >= max
/// or a non-positive resolution).
GridConfig parse_grid_section(const ConfigSection& section);

/// Parses a sensor section over `defaults` (absent keys keep their default).
/// `extra_keys` are keys the caller reads itself from the same section.
SensorConfig parse_sensor_section(const ConfigSection& section, const SensorConfig& defaults,
                                  std::initializer_list<std::string_view> extra_keys = {});
/// The human section: a sensor section plus fov_fraction in (0, 1] and
/// fov_fraction_of (sides or area).
HumanSensorConfig parse_human_section(const ConfigSection& section, const HumanSensorConfig& defaults);
/// An `occupancy` sub-section over `defaults`; validated.
OccupancyModel parse_occupancy_section(const ConfigSection& section, const OccupancyModel& defaults);

/// Reads the grid, human and robot sections of `file`.
/// Does not call file.finish(): the caller decides which other sections exist.
MapConfig parse_map_config(ConfigFile& file);

/// Loads a config that holds only map settings: parse_map_config + finish().
MapConfig load_map_config(const std::filesystem::path& path);

}  // namespace coexplore
