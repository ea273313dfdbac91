#pragma once
// Fuses range scans into an OccupancyGrid by exact raycasting: the log-odds
// update with OctoMap's per-scan rules, and the distance update of eq. 1.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "coexplore/map/grid_walk.h"
#include "coexplore/map/occupancy_grid.h"
#include "coexplore/map/occupancy_model.h"

namespace coexplore {

/// How one sensor's scans are fused.
struct ScanOptions {
  /// The sensor's hit and miss updates; its clamping bounds must be the map's.
  OccupancyModel model;
  /// Points farther than this from the origin are no-return rays: they clear
  /// the cells up to max_range and mark nothing occupied.
  double max_range = 5.0;
  /// Apply the distance update of eq. 1 (extend each hit ray by distance_max).
  bool update_distance = true;
  /// d_max of eq. 1: the robot's maximum sensor range.
  double distance_max = 5.0;

  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// What one integrate() call did.
struct ScanReport {
  int64_t rays = 0;               ///< finite points processed
  int64_t hits = 0;               ///< points that marked a cell occupied
  int64_t no_return = 0;          ///< points beyond max_range (cleared only)
  int64_t skipped_nonfinite = 0;  ///< NaN/inf points, never integrated
  int64_t cells_hit = 0;          ///< distinct cells updated as occupied
  int64_t cells_missed = 0;       ///< distinct cells updated as free
};

/// Integrates scans into one grid. Within a scan every cell is updated at most
/// once and a hit beats a miss, as OctoMap's insertPointCloud does: cells a ray
/// traverses before its end cell are misses, the end cell of a real return is a
/// hit, and the cell holding a truncated (max-range) end point is left alone.
/// Keeps per-cell scratch, so reuse one integrator per grid.
class ScanIntegrator {
 public:
  explicit ScanIntegrator(const GridGeometry& geometry);

  /// Fuses the world-frame points seen from `origin`.
  ScanReport integrate(OccupancyGrid& grid, const Eigen::Vector3d& origin,
                       std::span<const Eigen::Vector3f> points, const ScanOptions& options);

 private:
  class Pass;  // one integrate() call (scan_integrator.cc)

  void check_scan(const OccupancyGrid& grid, const Eigen::Vector3d& origin, const ScanOptions& options) const;
  void begin_scan();
  // Per cell: 2 s for a miss and 2 s + 1 for a hit in scan s (1 .. 127; the
  // marks are cleared when s wraps), so a cell was touched this scan iff its
  // mark is >= 2 s. One byte a cell keeps the array in the cache.
  std::vector<uint8_t> mark_;
  CellIndex dims_;                  // the grid shape everything below is sized for
  // Pass 1's per-point results (find_rays): the ScanRays arrays.
  std::vector<RayKind> kind_;
  std::vector<uint8_t> fast_;
  std::vector<double> end_[3];
  std::vector<int32_t> last_[3], hit_cell_[3];
  std::vector<int64_t> hit_;
  std::vector<double> t_hit_;
  std::vector<float> dist_table_;   // res * sqrt(k) for squared integer offsets k
  std::vector<int64_t> fresh_;      // a batch's untouched miss cells (run_scan_walks)
  std::vector<WalkTargets::Lowered> undo_;  // a batch's eq. 1 lowerings (run_scan_walks)
  uint8_t scan_ = 0;
};

}  // namespace coexplore
