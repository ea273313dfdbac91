#pragma once
// The `coexplore map` job as a library call: fuse one human observation (which
// marks the ROI) and any robot observations into the shared map, then write
// map.bt, cells.ply and stats.json together.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coexplore/io/config.h"
#include "coexplore/io/observation.h"
#include "coexplore/map/occupancy_grid.h"
#include "coexplore/map/scan_integrator.h"

namespace coexplore {

/// What fusing one observation did.
struct FusedObservation {
  std::string file;
  std::string sensor;  ///< "human" or "robot"
  int64_t points = 0;  ///< points handed to the integrator
  int64_t below_min_range = 0;
  int64_t roi_marked = 0;  ///< cells this observation marked as ROI (human only)
  ScanReport report;
};

struct FusedMap {
  OccupancyGrid grid;
  std::vector<FusedObservation> observations;
  int64_t skipped_nonfinite = 0;  ///< NaN/inf points over all observations

  /// map_stats_json plus the per-observation reports and totals.
  nlohmann::json stats() const;
};

/// Loads every observation first (so that bad input fails before any work),
/// then marks the ROI from the human camera's frustum (central fov_fraction, out
/// to the human range), integrates the human scan, then each robot scan in
/// order. Eq. 1's d_max is the robot's max range for all scans. Throws for an
/// observation whose `sensor` contradicts its role.
FusedMap fuse_observations(const MapConfig& config, const ObservationSpec& human,
                           const std::vector<ObservationSpec>& robots);

/// Writes out_dir/map.bt, cells.ply (binary) and stats.json, creating out_dir if
/// needed; all three are staged as temporaries and renamed only when all
/// succeeded.
void write_map_outputs(const FusedMap& map, const std::filesystem::path& out_dir);

}  // namespace coexplore
