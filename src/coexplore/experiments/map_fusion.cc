#include "coexplore/experiments/map_fusion.h"

#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/io/map_writers.h"

namespace coexplore {
namespace {

void check_role(const ObservationSpec& spec, const std::string& role) {
  if (!spec.sensor.empty() && spec.sensor != role) {
    throw std::invalid_argument(fmt::format("{}: sensor is '{}' but the observation was given as the {} observation",
                                            spec.file.string(), spec.sensor, role));
  }
}

// The engine refuses non-finite points; a file's NaN points (an organised
// cloud's holes) are dropped here and counted.
std::vector<Eigen::Vector3f> finite_points(const std::vector<Eigen::Vector3f>& points) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size());
  for (const Eigen::Vector3f& p : points)
    if (p.allFinite()) out.push_back(p);
  return out;
}

FusedObservation fuse_one(Explorer& explorer, const ObservationSpec& spec, const ObservationScan& scan, bool human,
                          double t) {
  FusedObservation fo;
  fo.file = spec.file.string();
  fo.sensor = human ? "human" : "robot";
  const std::vector<Eigen::Vector3f> points = finite_points(scan.points);
  const Eigen::Isometry3d& pose = spec.world_from_sensor;
  const FrameReport r = human ? explorer.add_human_view(t, pose, points, PointFrame::kWorld)
                              : explorer.add_robot_frame(t, pose, points, PointFrame::kWorld);
  fo.points = r.points;
  fo.below_min_range = scan.below_min_range;
  fo.roi_marked = r.roi_marked;
  fo.report = r.scan;
  fo.report.skipped_nonfinite = static_cast<int64_t>(scan.points.size()) - r.points;
  return fo;
}

}  // namespace

nlohmann::json FusedMap::stats() const {
  nlohmann::json j = explorer->stats();
  j.erase("objective");  // the map job plans nothing
  j.erase("plans");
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
  std::vector<ObservationScan> scans;
  scans.push_back(load_observation_scan(human, config.human));
  for (const auto& r : robots) scans.push_back(load_observation_scan(r, config.robot));

  ExplorerConfig engine;
  engine.map = config;
  engine.objective.max_range = config.robot.camera.max_range();  // the one range (DECISIONS.md, Engine)
  engine.always_update_distance = true;
  FusedMap map{std::make_unique<Explorer>(engine, "oavi"), {}, 0};
  for (size_t k = 0; k < scans.size(); ++k) {
    const bool is_human = k == 0;
    const ObservationSpec& spec = is_human ? human : robots[k - 1];
    try {
      map.observations.push_back(fuse_one(*map.explorer, spec, scans[k], is_human, static_cast<double>(k)));
    } catch (const std::exception& e) {
      throw std::invalid_argument(fmt::format("{}: {}", spec.file.string(), e.what()));
    }
    map.skipped_nonfinite += map.observations.back().report.skipped_nonfinite;
  }
  return map;
}

void write_map_outputs(const FusedMap& map, const std::filesystem::path& out_dir) {
  write_map_outputs(map.grid(), map.stats(), out_dir);
}

}  // namespace coexplore
