#include "coexplore/map/scan_integrator.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/base/allocation.h"
#include "coexplore/map/grid_walk.h"
#include "coexplore/map/voxel_traversal.h"

namespace coexplore {
namespace {

// contains(p) and, when it holds, cell_of(p) into c, from one quotient per axis
// (the same quotient both compute).
inline bool cell_inside(const GridGeometry& g, const Eigen::Vector3d& p, CellIndex& c) {
  for (int a = 0; a < 3; ++a) {
    const double q = (p[a] - g.min()[a]) / g.resolution();
    if (!(q >= 0.0 && q < g.dims()[a])) return false;
    c[a] = static_cast<int>(q);  // q >= 0: truncation is the floor
  }
  return true;
}

}  // namespace

void ScanOptions::validate() const {
  model.validate();
  if (!(max_range > 0.0 && std::isfinite(max_range))) {
    throw std::invalid_argument(fmt::format("max_range must be positive, got {}", max_range));
  }
  if (update_distance && !(distance_max > 0.0 && std::isfinite(distance_max))) {
    throw std::invalid_argument(fmt::format("distance_max must be positive, got {}", distance_max));
  }
}

ScanIntegrator::ScanIntegrator(const GridGeometry& geometry)
    // Three bytes past the last cell: the lanes gather four bytes a cell (grid_walk.cc).
    : mark_(filled_vector(static_cast<size_t>(geometry.num_cells()) + 3, uint8_t{0},
                          "the scan integrator's cell marks")),
      dims_(geometry.dims()),
      fresh_(filled_vector(kMaxWalks * max_grid_walk_cells(geometry), int64_t{0},
                           "the scan integrator's walk buffers")),
      undo_(filled_vector(kMaxWalks * max_grid_walk_cells(geometry), WalkTargets::Lowered{0, 0.0f},
                          "the scan integrator's undo log of eq. 1")) {
  // res * |offset| for every integer offset inside the grid, indexed by the
  // squared offset: the same double sqrt as computing it per cell.
  const Eigen::Vector3d n = geometry.dims().cast<double>();
  const auto max_d2 = static_cast<size_t>(n.squaredNorm());
  dist_table_ = filled_vector(max_d2 + 1, 0.0f, "eq. 1's distance table (one entry per squared cell offset)");
  for (size_t k = 0; k <= max_d2; ++k) {
    dist_table_[k] = static_cast<float>(geometry.resolution() * std::sqrt(static_cast<double>(k)));
  }
}

void ScanIntegrator::begin_scan() {
  if (++scan_ > 127) {  // wrap: forget old marks
    std::fill(mark_.begin(), mark_.end(), 0);
    scan_ = 1;
  }
}

// One integrate() call: the scan's options and counters, the miss and
// distance updates, and the runs of walks that go in lanes.
class ScanIntegrator::Pass {
 public:
  Pass(ScanIntegrator& in, OccupancyGrid& grid, const Eigen::Vector3d& origin, const ScanOptions& options)
      : in_(in),
        grid_(grid),
        g_(grid.geometry()),
        origin_(origin),
        start_(g_, origin),
        options_(options),
        distance_(options.update_distance),
        touched_(static_cast<uint8_t>(in.scan_ << 1)),
        l_hit_(options.model.l_hit()),
        l_miss_(options.model.l_miss()),
        table_(in.dist_table_.data()),
        cell_distance_(grid.distance_data_mut()) {
    targets_.mark = in.mark_.data();
    targets_.touched = touched_;
    targets_.distance = cell_distance_;
    targets_.table = table_;
    targets_.resolution = g_.resolution();
    const size_t cap = in.fresh_.size() / kMaxWalks;
    for (int k = 0; k < kMaxWalks; ++k) targets_.fresh[k] = in.fresh_.data() + k * cap;
    targets_.undo = in.undo_.data();
  }

  /// Pass 1: every real return marks its cell occupied, before any miss, so
  /// that a miss from another ray cannot pre-empt a hit.
  void mark_hits(std::span<const Eigen::Vector3f> points);
  /// Pass 2: the misses along every ray, and eq. 1 along the hit rays.
  void clear_rays(size_t n);
  ScanReport report() const { return report_; }

 private:
  void miss(int64_t idx) {
    if (in_.mark_[idx] < touched_) {
      in_.mark_[idx] = touched_;
      grid_.add_log_odds(idx, l_miss_);
      ++report_.cells_missed;
    }
  }
  // Eq. 1: d_i = min(d_i, res * |offset from the hit cell|).
  void lower(int64_t idx, int d2) {
    float& d = cell_distance_[idx];
    d = std::min(d, table_[d2]);
  }
  Eigen::Vector3d end(size_t k) const { return {in_.end_[0][k], in_.end_[1][k], in_.end_[2][k]}; }
  void traverse(size_t k);
  void run_walks(size_t first, size_t n);

  ScanIntegrator& in_;
  OccupancyGrid& grid_;
  const GridGeometry& g_;
  const Eigen::Vector3d origin_;
  const WalkStart start_;  // the walks' common start: the origin
  const ScanOptions& options_;
  const bool distance_;
  const uint8_t touched_;
  const float l_hit_, l_miss_;
  const float* const table_;
  float* const cell_distance_;
  WalkTargets targets_;
  ScanRays rays_;
  ScanReport report_;
};

void ScanIntegrator::Pass::mark_hits(std::span<const Eigen::Vector3f> points) {
  const uint8_t hit_mark = touched_ | 1u;
  const size_t n = points.size();
  in_.kind_.resize(n);
  in_.fast_.resize(n);
  in_.hit_.resize(n);
  in_.t_hit_.resize(n);
  for (int a = 0; a < 3; ++a) {
    in_.end_[a].resize(n);
    in_.last_[a].resize(n);
    in_.hit_cell_[a].resize(n);
  }
  rays_ = {in_.kind_.data(),
           in_.fast_.data(),
           {in_.end_[0].data(), in_.end_[1].data(), in_.end_[2].data()},
           {in_.last_[0].data(), in_.last_[1].data(), in_.last_[2].data()},
           {in_.hit_cell_[0].data(), in_.hit_cell_[1].data(), in_.hit_cell_[2].data()},
           in_.hit_.data(),
           in_.t_hit_.data()};
  const RaySetup setup{origin_, g_.contains(origin_), options_.max_range, distance_, options_.distance_max};
  report_.no_return = find_rays(g_, setup, points, rays_);
  for (size_t k = 0; k < n; ++k) {
    const RayKind kind = in_.kind_[k];
    if (kind == RayKind::kSkipped) {
      ++report_.skipped_nonfinite;
      continue;
    }
    ++report_.rays;
    if (kind == RayKind::kClear) continue;  // no return, or a return outside the map: it only clears
    const int64_t idx = in_.hit_[k];  // find_rays' index of the hit cell
    ++report_.hits;
    if (kind == RayKind::kHit && distance_) lower(idx, 0);  // a zero-length ray: its cell is the hit
    if (in_.mark_[idx] != hit_mark) {
      in_.mark_[idx] = hit_mark;
      grid_.add_log_odds(idx, l_hit_);
      ++report_.cells_hit;
    }
  }
}

// One walk per ray: to the point (a hit), to its truncation at max range or
// to the grid border (a clearing ray), or to d_max behind the hit (eq. 1's
// extended ray, METHOD.md §3). The walk to a point always ends in
// floor(point) (see traverse_segment), so "every visited cell but the last"
// is exactly OctoMap's computeRayKeys set. The end cell of a hit ray carries
// this scan's hit mark and is skipped by the mark test; the end cell of a
// truncated ray is its walk's last cell. Runs of walks with both ends inside
// the grid go in lanes; each records the miss cells this scan has not
// touched yet, and the records are applied in ray order (a cell two walks
// record is updated by the first). A ray that needs the clipping walk ends
// the run, so every miss lands in the same order as one ray after the other
// (the entropy sums see the same sequence).
void ScanIntegrator::Pass::clear_rays(size_t n) {
  static_assert(kMaxWalks == 8, "a run of fast walks is read as one 8-byte word");
  size_t first = 0;  // the run of fast walks [first, k)
  for (size_t k = 0; k < n; ++k) {
    // Most runs are eight fast walks (fast implies a finite point): one word's test.
    if (k == first && k + kMaxWalks <= n) {
      uint64_t word;
      std::memcpy(&word, in_.fast_.data() + k, sizeof word);
      if (word == 0x0101010101010101ull) {
        run_walks(k, kMaxWalks);
        k += kMaxWalks - 1;
        first = k + 1;
        continue;
      }
    }
    if (in_.kind_[k] != RayKind::kSkipped && in_.fast_[k]) {
      if (k + 1 - first == kMaxWalks) {
        run_walks(first, kMaxWalks);
        first = k + 1;
      }
      continue;
    }
    run_walks(first, k - first);
    first = k + 1;
    if (in_.kind_[k] != RayKind::kSkipped) traverse(k);
  }
  run_walks(first, n - first);
}

// The clipped walk of ray k: the origin is outside the grid, or the end is
// and no cut before the border serves.
void ScanIntegrator::Pass::traverse(size_t k) {
  const Eigen::Vector3d e = end(k);
  const int64_t hit = in_.hit_[k];
  switch (in_.kind_[k]) {
    case RayKind::kHitAndDistance: {
      const CellIndex hc(in_.hit_cell_[0][k], in_.hit_cell_[1][k], in_.hit_cell_[2][k]);
      const double t_hit = in_.t_hit_[k];
      bool before = true;
      traverse_segment(g_, origin_, e, [&](const CellIndex& c, int64_t idx, double t, double) {
        if (before && (idx == hit || t >= t_hit)) before = false;
        if (before) miss(idx);
        lower(idx, static_cast<int>((c - hc).squaredNorm()));
        return true;
      });
      break;
    }
    case RayKind::kHit:
      traverse_segment(g_, origin_, e, [&](const CellIndex&, int64_t idx, double, double) {
        miss(idx);
        return true;
      });
      break;
    default: {
      // The cell holding the truncated end point itself is left alone.
      CellIndex last;
      const int64_t end_idx = cell_inside(g_, e, last) ? g_.linear(last) : -1;
      traverse_segment(g_, origin_, e, [&](const CellIndex&, int64_t idx, double, double) {
        if (idx != end_idx) miss(idx);
        return true;
      });
    }
  }
}

// Runs the walks of rays first .. first + n - 1 and applies their records in
// ray order: a cell recorded by two walks is updated by the first, and the
// mark test skips it for the second.
void ScanIntegrator::Pass::run_walks(size_t first, size_t n) {
  if (n == 0) return;
  size_t count[kMaxWalks];
  run_scan_walks(start_, rays_, first, static_cast<int>(n), targets_, count);
  // The walks with records, found without a branch per walk: most have none.
  unsigned recorded = 0;
  for (size_t k = 0; k < n; ++k) recorded |= unsigned(count[k] != 0) << k;
  for (; recorded != 0; recorded &= recorded - 1) {
    const int k = __builtin_ctz(recorded);
    for (size_t i = 0; i < count[k]; ++i) miss(targets_.fresh[k][i]);
  }
}

void ScanIntegrator::check_scan(const OccupancyGrid& grid, const Eigen::Vector3d& origin,
                                const ScanOptions& options) const {
  const GridGeometry& g = grid.geometry();
  // The walk buffers and the distance table are sized by the grid's shape, not only its cell count.
  if (g.dims() != dims_) {
    throw std::invalid_argument(fmt::format("ScanIntegrator built for a {} x {} x {} grid used with a {} x {} x {} grid",
                                            dims_.x(), dims_.y(), dims_.z(), g.dims().x(), g.dims().y(),
                                            g.dims().z()));
  }
  if (!origin.allFinite()) {
    throw std::invalid_argument(fmt::format("scan origin is not finite, got ({}, {}, {})", origin.x(),
                                            origin.y(), origin.z()));
  }
  options.validate();
  if (!options.model.same_clamping(grid.model())) {
    throw std::invalid_argument(fmt::format(
        "the sensor's clamping bounds [{}, {}] differ from the map's [{}, {}]: the map has one clamping range",
        options.model.p_min, options.model.p_max, grid.model().p_min, grid.model().p_max));
  }
}

ScanReport ScanIntegrator::integrate(OccupancyGrid& grid, const Eigen::Vector3d& origin,
                                     std::span<const Eigen::Vector3f> points, const ScanOptions& options) {
  check_scan(grid, origin, options);
  begin_scan();
  Pass pass(*this, grid, origin, options);
  pass.mark_hits(points);
  pass.clear_rays(points.size());
  return pass.report();
}

}  // namespace coexplore
