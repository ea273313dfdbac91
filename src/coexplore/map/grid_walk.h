#pragma once
// The scan integrator's per-ray work in lanes (AVX-512's eight or AVX2's four
// where the CPU has them, base/simd.h; bit for bit as one at a time). Pass 1 sorts the points
// into hits and clearing rays and finds each ray's walk; pass 2 runs the
// walks. A walk is a segment whose two ends lie inside the grid, ending in
// the end cell (voxel_walk.h: steered, or in lanes unsteered and checked at
// its last cell), so that the last cell is floor(end) and every cell lies
// between the two end cells: no clipping, and the one bounds check is a
// clamp of a lane gone astray, which runs again steered. Each
// cell is dealt with as the walk reaches it: eq. 1's distance is lowered in
// place, and a miss cell that this scan has not touched yet is recorded for
// the integrator, which applies the records in ray order.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>

#include "coexplore/map/grid_geometry.h"
#include "coexplore/map/voxel_walk.h"

namespace coexplore {

/// What a point of a scan is, and what its walk's cells are for (METHOD.md §1.2 and §3).
enum class RayKind : uint8_t {
  kSkipped,         ///< not finite: no walk
  kHit,             ///< a hit: misses at every cell (the hit cell carries this scan's hit mark)
  kHitAndDistance,  ///< a hit with eq. 1: misses before the hit cell, eq. 1 along the extended walk
  kClear,           ///< beyond max range or outside the grid: misses at every cell but the last
};

/// One scan's settings for pass 1.
struct RaySetup {
  Eigen::Vector3d origin;
  bool origin_inside = false;
  double max_range = 0.0;
  bool distance = false;  ///< eq. 1
  double distance_max = 0.0;
};

/// Pass 1's results, arrays indexed by point.
struct ScanRays {
  RayKind* kind;
  /// 1 where the walk is a grid walk (run_scan_walks), 0 where it needs the
  /// clipped traverse_segment (or is no walk).
  uint8_t* fast;
  /// The walk's end: the point, its max-range truncation or eq. 1's extension
  /// (cut just before the border); the end's cell, where fast.
  double* end[3];
  int32_t* last[3];
  /// A hit's cell, its index (-1 where no hit), and (kHitAndDistance) the
  /// hit point's fraction of the walk.
  int32_t* hit_cell[3];
  int64_t* hit;
  double* t_hit;
};

/// Pass 1: the kind and walk of every point, as the integrator's rules
/// (ScanIntegrator) define them. Returns the number of finite points beyond
/// max range.
int64_t find_rays(const GridGeometry& g, const RaySetup& setup, std::span<const Eigen::Vector3f> points,
                  const ScanRays& out);

/// The common start of a scan's walks (inside the grid): its cell and, per
/// axis and direction, the distance to the first face, found once.
struct WalkStart {
  WalkStart(const GridGeometry& g, const Eigen::Vector3d& start);

  Eigen::Vector3d start;
  CellIndex cell;
  int64_t idx;
  int64_t cells;  // the grid's cell count
  double res;
  double up[3], down[3];  // the faces' coordinates minus the start's, as begin_voxel_walk computes them
  int64_t stride[3];
};

/// The most walks run_scan_walks takes at once.
inline constexpr int kMaxWalks = 8;

/// Where the walks' cells go.
struct WalkTargets {
  /// Per cell (padded by 3 bytes): values >= `touched` were set by this scan.
  const uint8_t* mark = nullptr;
  uint8_t touched = 0;
  /// Eq. 1: the distance per cell, and res * sqrt(k) as a float by squared
  /// offset k (the lanes compute it: the same double operations).
  float* distance = nullptr;
  const float* table = nullptr;
  double resolution = 0.0;
  /// Walk k's miss cells whose mark is below `touched`, in walk order; each
  /// holds max_grid_walk_cells entries.
  int64_t* fresh[kMaxWalks] = {};
  /// Eq. 1 in lanes: the distances a group's walks lowered, with the values
  /// they replaced, to be put back if a walk went astray; kMaxWalks *
  /// max_grid_walk_cells entries (required with eq. 1).
  struct Lowered {
    int64_t cell;
    float distance;
  };
  Lowered* undo = nullptr;
};

/// Most cells one walk in g can yield: each axis steps at most dims - 1 times.
inline size_t max_grid_walk_cells(const GridGeometry& g) { return size_t(g.dims().sum()) + 1; }

/// Runs the walks of rays first .. first + n - 1 (n <= kMaxWalks, all fast)
/// into `out`: walk k's records go to out.fresh[k], fresh_count[k] of them.
/// Each is bit for bit begin_voxel_walk's walk from the start to its end,
/// steered to its last cell (rays.last, taken as given), eq. 1's offsets from
/// its hit cell. `out` needs every field (`undo` for eq. 1 in lanes).
void run_scan_walks(const WalkStart& start, const ScanRays& rays, size_t first, int n, const WalkTargets& out,
                    size_t* fresh_count);

}  // namespace coexplore
