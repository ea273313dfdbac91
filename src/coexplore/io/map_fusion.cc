#include "coexplore/io/map_fusion.h"

#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/io/atomic_file.h"
#include "coexplore/io/map_writers.h"
#include "coexplore/map/roi_frustum.h"

namespace coexplore {
namespace fs = std::filesystem;

namespace {
void check_role(const ObservationSpec& spec, const std::string& role) {
  if (!spec.sensor.empty() && spec.sensor != role) {
    throw std::invalid_argument(fmt::format("{}: sensor is '{}' but the observation was given as the {} observation",
                                            spec.file.string(), spec.sensor, role));
  }
}
}  // namespace

nlohmann::json FusedMap::stats() const {
  nlohmann::json j = map_stats_json(grid);
  j["skipped_nonfinite"] = skipped_nonfinite;
  nlohmann::json obs = nlohmann::json::array();
  for (const FusedObservation& o : observations) {
    obs.push_back({{"file", o.file},
                   {"sensor", o.sensor},
                   {"points", o.points},
                   {"below_min_range", o.below_min_range},
                   {"roi_marked", o.roi_marked},
                   {"scan", scan_report_json(o.report)}});
  }
  j["observations"] = obs;
  return j;
}

FusedMap fuse_observations(const MapConfig& config, const ObservationSpec& human,
                           const std::vector<ObservationSpec>& robots) {
  check_role(human, "human");
  for (const auto& r : robots) check_role(r, "robot");
  const GridGeometry geometry = config.grid.geometry();
  std::vector<ObservationScan> scans;
  scans.push_back(load_observation_scan(human, config.human));
  for (const auto& r : robots) scans.push_back(load_observation_scan(r, config.robot));

  FusedMap map{OccupancyGrid(geometry), {}, 0};
  ScanIntegrator integrator(geometry);
  const double d_max = config.robot.camera.max_range();
  for (size_t k = 0; k < scans.size(); ++k) {
    const bool is_human = k == 0;
    const ObservationSpec& spec = is_human ? human : robots[k - 1];
    const SensorConfig& sensor = is_human ? static_cast<const SensorConfig&>(config.human) : config.robot;
    FusedObservation fo;
    fo.file = spec.file.string();
    fo.sensor = is_human ? "human" : "robot";
    if (is_human) {
      const RoiFrustum frustum(config.human.camera, spec.world_from_sensor, config.human.camera.max_range(),
                               config.human.fov_fraction, geometry.is_planar());
      fo.roi_marked = mark_roi(map.grid, frustum);
    }
    fo.points = static_cast<int64_t>(scans[k].points.size());
    fo.below_min_range = scans[k].below_min_range;
    fo.report = integrator.integrate(map.grid, scans[k].origin, scans[k].points, sensor.scan_options(d_max));
    map.skipped_nonfinite += fo.report.skipped_nonfinite;
    map.observations.push_back(std::move(fo));
  }
  return map;
}

void write_map_outputs(const FusedMap& map, const fs::path& out_dir) {
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec)) {
    throw std::runtime_error(fmt::format("{}: exists and is not a directory", out_dir.string()));
  }
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create {}: {}", out_dir.string(), ec.message()));
  AtomicFileSet files;
  files.stage(out_dir / "map.bt", [&](std::ostream& out) { write_octomap_bt(out, map.grid); });
  files.stage(out_dir / "cells.ply",
              [&](std::ostream& out) { write_cells_ply(out, map.grid, PlyFormat::kBinaryLittleEndian); });
  files.stage(out_dir / "stats.json", [&](std::ostream& out) { write_json(out, map.stats()); });
  files.commit();
}

}  // namespace coexplore
