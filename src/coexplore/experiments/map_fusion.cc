#include "coexplore/experiments/map_fusion.h"

#include <fmt/format.h>
#include <stdexcept>

namespace coexplore {
namespace {

void check_role(const ObservationSpec& spec, const std::string& role) {
  if (!spec.sensor.empty() && spec.sensor != role) {
    throw std::invalid_argument(fmt::format("{}: sensor is '{}' but the observation was given as the {} observation",
                                            spec.file.string(), spec.sensor, role));
  }
}

FusedObservation fuse_one(Explorer& explorer, const ObservationSpec& spec, const ObservationScan& scan, bool human,
                          double t) {
  FusedObservation fo;
  fo.file = spec.file.string();
  fo.sensor = human ? "human" : "robot";
  const Eigen::Isometry3d& pose = spec.world_from_sensor;
  const FrameReport r = human ? explorer.add_human_view(t, pose, scan.points, PointFrame::kWorld)
                              : explorer.add_robot_frame(t, pose, scan.points, PointFrame::kWorld);
  fo.points = r.points;
  fo.below_min_range = scan.below_min_range;
  fo.roi_marked = r.roi_marked;
  fo.report = r.scan;
  return fo;
}

}  // namespace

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
  engine.skip_nonfinite_points = true;
  FusedMap map{std::make_unique<Explorer>(engine, "oavi"), {}};
  for (size_t k = 0; k < scans.size(); ++k) {
    const bool is_human = k == 0;
    const ObservationSpec& spec = is_human ? human : robots[k - 1];
    try {
      map.observations.push_back(fuse_one(*map.explorer, spec, scans[k], is_human, static_cast<double>(k)));
    } catch (const std::exception& e) {
      throw std::invalid_argument(fmt::format("{}: {}", spec.file.string(), e.what()));
    }
  }
  return map;
}

void write_map_outputs(const FusedMap& map, const std::filesystem::path& out_dir) { map.explorer->save(out_dir); }

}  // namespace coexplore
