#pragma once
// The `coexplore map` job: fuse one human observation (which marks the ROI)
// and any robot observations into the shared map through the engine, then
// write map.bt, cells.ply and stats.json together.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coexplore/engine/explorer.h"
#include "coexplore/io/config.h"
#include "coexplore/io/observation.h"

namespace coexplore {

/// What fusing one observation did (`coexplore map` logs a line of it).
struct FusedObservation {
  std::string file;
  std::string sensor;  ///< "human" or "robot"
  int64_t points = 0;  ///< finite points fused
  int64_t below_min_range = 0;
  int64_t roi_marked = 0;  ///< cells this observation marked as ROI (human only)
  ScanReport report;       ///< its skipped_nonfinite counts the NaN/inf points the engine dropped
};

/// The fused map: the engine that holds it (whose stats() are the job's
/// stats.json) and a record per observation file.
struct FusedMap {
  std::unique_ptr<Explorer> explorer;
  std::vector<FusedObservation> observations;

  const OccupancyGrid& grid() const { return explorer->map(); }
};

/// Loads every observation first (so that bad input fails before any work),
/// then feeds the engine the human view (t = 0) and each robot scan in order
/// (t = 1, 2, ...). Eq. 1 is always applied, with d_max the robot's max
/// range; NaN/inf points (an organised cloud's holes) are dropped and counted
/// (ExplorerConfig::skip_nonfinite_points). Throws for an observation whose
/// `sensor` contradicts its role.
FusedMap fuse_observations(const MapConfig& config, const ObservationSpec& human,
                           const std::vector<ObservationSpec>& robots);

/// Writes out_dir/map.bt, cells.ply and stats.json (the engine's stats()) all
/// or none: Explorer::save.
void write_map_outputs(const FusedMap& map, const std::filesystem::path& out_dir);

}  // namespace coexplore
