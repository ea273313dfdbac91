#include "coexplore/map/scan_integrator.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/map/grid_walk.h"
#include "coexplore/map/voxel_traversal.h"

namespace coexplore {
namespace {

// The fraction of the segment start -> end (start inside the grid) at which it
// leaves the grid box.
inline double exit_fraction(const GridGeometry& g, const Eigen::Vector3d& start, const Eigen::Vector3d& end) {
  const Eigen::Vector3d d = end - start;
  const Eigen::Vector3d lo = g.min(), hi = g.max();
  double t = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0) t = std::min(t, (hi[a] - start[a]) / d[a]);
    if (d[a] < 0.0) t = std::min(t, (lo[a] - start[a]) / d[a]);
  }
  return t;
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
    : mark_(geometry.num_cells(), 0), dims_(geometry.dims()) {
  const size_t walk_cells = 4 * max_grid_walk_cells(geometry);  // four walks, interleaved
  walk_idx_.resize(walk_cells);
  walk_t_.resize(walk_cells);
  walk_d2_.resize(walk_cells);
  // res * |offset| for every integer offset inside the grid, indexed by the
  // squared offset: the same double sqrt as computing it per cell.
  const Eigen::Vector3d n = geometry.dims().cast<double>();
  const auto max_d2 = static_cast<size_t>(n.squaredNorm());
  dist_table_.resize(max_d2 + 1);
  for (size_t k = 0; k <= max_d2; ++k) {
    dist_table_[k] = static_cast<float>(geometry.resolution() * std::sqrt(static_cast<double>(k)));
  }
}

bool ScanIntegrator::begin_scan() {
  if (++scan_ >= (1u << 31)) {  // wrap: forget old marks
    std::fill(mark_.begin(), mark_.end(), 0);
    scan_ = 1;
  }
  return true;
}

// One integrate() call: the scan's options and counters, the miss and
// distance updates, and the queue that runs four walks at once.
class ScanIntegrator::Pass {
 public:
  Pass(ScanIntegrator& in, OccupancyGrid& grid, const Eigen::Vector3d& origin, const ScanOptions& options)
      : in_(in),
        grid_(grid),
        g_(grid.geometry()),
        origin_(origin),
        origin_inside_(g_.contains(origin)),
        options_(options),
        distance_(options.update_distance),
        touched_(in.scan_ << 1),
        l_hit_(options.model.l_hit()),
        l_miss_(options.model.l_miss()),
        table_(in.dist_table_.data()),
        cell_distance_(grid.distance_data_mut()) {}

  /// Pass 1: every real return marks its cell occupied, before any miss, so
  /// that a miss from another ray cannot pre-empt a hit.
  void mark_hits(std::span<const Eigen::Vector3f> points);
  /// Pass 2: the misses along every ray, and eq. 1 along the hit rays.
  void clear_rays(std::span<const Eigen::Vector3f> points);
  ScanReport report() const { return report_; }

 private:
  // What a queued walk's cells are for.
  enum class Use : uint8_t { kHitAndDistance, kHit, kClear };
  struct Queued {
    GridWalk walk;
    Use use;
    int64_t cell;  // the hit cell (kHitAndDistance) or the truncated end cell (kClear)
    double t_hit;  // kHitAndDistance: the hit point's fraction of the walk
  };

  void miss(int64_t idx) {
    if ((in_.mark_[idx] >> 1) != in_.scan_) {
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
  void hit_ray_with_distance(const Eigen::Vector3d& p, int64_t hit);
  void hit_ray(const Eigen::Vector3d& p, int64_t hit);
  void clear_ray(const Eigen::Vector3d& p);
  void apply(const Queued& q, const int64_t* idx, const double* t, const double* d2, size_t n, size_t stride);
  void enqueue(const Queued& q) {
    queue_[queued_++] = q;
    if (queued_ == 4) flush();
  }
  void flush();

  ScanIntegrator& in_;
  OccupancyGrid& grid_;
  const GridGeometry& g_;
  const Eigen::Vector3d origin_;
  const bool origin_inside_;
  const ScanOptions& options_;
  const bool distance_;
  const uint32_t touched_;
  const float l_hit_, l_miss_;
  const float* const table_;
  float* const cell_distance_;
  ScanReport report_;
  Queued queue_[4];
  size_t queued_ = 0;
};

void ScanIntegrator::Pass::mark_hits(std::span<const Eigen::Vector3f> points) {
  const uint32_t hit_mark = touched_ | 1u;
  in_.ray_end_.assign(points.size(), RayEnd::kClear);
  in_.hit_cell_.resize(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d p = points[k].cast<double>();
    if (!p.allFinite()) {
      ++report_.skipped_nonfinite;
      in_.ray_end_[k] = RayEnd::kSkipped;
      continue;
    }
    ++report_.rays;
    if ((p - origin_).norm() > options_.max_range) {
      ++report_.no_return;
      continue;
    }
    if (!g_.contains(p)) continue;  // a return outside the bounded map: clear up to the border
    const int64_t idx = g_.linear(g_.cell_of(p));
    in_.ray_end_[k] = RayEnd::kHit;
    in_.hit_cell_[k] = idx;
    ++report_.hits;
    if (in_.mark_[idx] != hit_mark) {
      in_.mark_[idx] = hit_mark;
      grid_.add_log_odds(idx, l_hit_);
      ++report_.cells_hit;
    }
  }
}

// The walk to a point always ends in floor(point) (see traverse_segment), so
// "every visited cell but the last" is exactly OctoMap's computeRayKeys set.
// The end cell of a hit ray carries this scan's hit mark and is skipped by the
// mark test; the end cell of a truncated ray is skipped by index. Walks with
// both ends inside the grid are queued and run four at a time, then applied in
// ray order; a ray that needs the clipping walk flushes the queue first, so
// every miss lands in the same order as one ray after the other (the entropy
// sums see the same sequence).
void ScanIntegrator::Pass::clear_rays(std::span<const Eigen::Vector3f> points) {
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d p = points[k].cast<double>();
    switch (in_.ray_end_[k]) {
      case RayEnd::kSkipped: break;
      case RayEnd::kHit:
        // One walk per hit ray, to d_max behind it when eq. 1 is on.
        if (distance_ && (p - origin_).norm() > 0.0) hit_ray_with_distance(p, in_.hit_cell_[k]);
        else hit_ray(p, in_.hit_cell_[k]);
        break;
      case RayEnd::kClear: clear_ray(p); break;
    }
  }
  flush();
}

// One walk from the origin to d_max behind the hit (eq. 1's extended ray,
// METHOD.md §3): the cells before the hit cell are misses, every cell gets
// the distance.
void ScanIntegrator::Pass::hit_ray_with_distance(const Eigen::Vector3d& p, int64_t hit) {
  const Eigen::Vector3d ray = p - origin_;
  const CellIndex hc = g_.cell_of(p);
  const double extend = options_.distance_max / ray.norm();
  const Eigen::Vector3d end = p + ray * extend;
  double t_hit = 1.0 / (1.0 + extend);
  // An extension leaving the grid is cut just before the border, so the fast
  // walk serves it too (t rescaled to the cut segment).
  double cut = 1.0;
  if (origin_inside_ && !g_.contains(end)) {
    cut = exit_fraction(g_, origin_, end) * (1.0 - 1e-9);
    if (cut > t_hit && g_.contains(Eigen::Vector3d(origin_ + (end - origin_) * cut))) t_hit /= cut;
    else cut = 0.0;
  }
  if (origin_inside_ && cut > 0.0) {
    const Eigen::Vector3d stop = cut == 1.0 ? end : Eigen::Vector3d(origin_ + (end - origin_) * cut);
    enqueue({make_grid_walk(g_, origin_, stop, hc), Use::kHitAndDistance, hit, t_hit});
    return;
  }
  flush();
  bool before = true;
  traverse_segment(g_, origin_, end, [&](const CellIndex& c, int64_t idx, double t, double) {
    if (before && (idx == hit || t >= t_hit)) before = false;
    if (before) miss(idx);
    lower(idx, static_cast<int>((c - hc).squaredNorm()));
    return true;
  });
}

void ScanIntegrator::Pass::hit_ray(const Eigen::Vector3d& p, int64_t hit) {
  if (distance_) lower(hit, 0);  // a zero-length ray: its cell is the hit
  if (origin_inside_) {
    enqueue({make_grid_walk(g_, origin_, p, CellIndex::Zero()), Use::kHit, hit, 0.0});
    return;
  }
  flush();
  traverse_segment(g_, origin_, p, [&](const CellIndex&, int64_t idx, double, double) {
    miss(idx);
    return true;
  });
}

// No return (or a return outside the map): clear up to the truncated end,
// leaving the cell that holds the truncated end point itself.
void ScanIntegrator::Pass::clear_ray(const Eigen::Vector3d& p) {
  const Eigen::Vector3d ray = p - origin_;
  const double range = ray.norm();
  const double max_range = options_.max_range;
  const Eigen::Vector3d end = range > max_range ? Eigen::Vector3d(origin_ + ray * (max_range / range)) : p;
  const bool end_inside = g_.contains(end);
  const int64_t end_idx = end_inside ? g_.linear(g_.cell_of(end)) : -1;
  if (origin_inside_ && end_inside) {
    enqueue({make_grid_walk(g_, origin_, end, CellIndex::Zero()), Use::kClear, end_idx, 0.0});
    return;
  }
  flush();
  traverse_segment(g_, origin_, end, [&](const CellIndex&, int64_t idx, double, double) {
    if (idx != end_idx) miss(idx);
    return true;
  });
}

void ScanIntegrator::Pass::apply(const Queued& q, const int64_t* idx, const double* t, const double* d2, size_t n,
                                 size_t stride) {
  switch (q.use) {
    case Use::kHitAndDistance:
      // The cells before the hit cell are misses ("before" ends at the hit
      // cell, or at the hit point's fraction should rounding step past it);
      // every cell of the extended ray gets the distance.
      for (size_t i = 0; i < n && idx[i * stride] != q.cell && t[i * stride] < q.t_hit; ++i) miss(idx[i * stride]);
      for (size_t i = 0; i < n; ++i) lower(idx[i * stride], static_cast<int>(d2[i * stride]));
      break;
    case Use::kHit:
      // The hit cell carries this scan's hit mark: the miss test skips it.
      for (size_t i = 0; i < n; ++i) miss(idx[i * stride]);
      break;
    case Use::kClear:
      for (size_t i = 0; i < n; ++i)
        if (idx[i * stride] != q.cell) miss(idx[i * stride]);
      break;
  }
}

void ScanIntegrator::Pass::flush() {
  int64_t* const w_idx = in_.walk_idx_.data();
  double* const w_t = in_.walk_t_.data();
  double* const w_d2 = in_.walk_d2_.data();
  double* const d2 = distance_ ? w_d2 : nullptr;
  if (queued_ == 4) {
    const GridWalk* const w[4] = {&queue_[0].walk, &queue_[1].walk, &queue_[2].walk, &queue_[3].walk};
    size_t count[4];
    run_grid_walks4(w, w_idx, w_t, d2, count);
    for (size_t lane = 0; lane < 4; ++lane) apply(queue_[lane], w_idx + lane, w_t + lane, w_d2 + lane, count[lane], 4);
  } else {
    for (size_t k = 0; k < queued_; ++k) {
      const size_t n = run_grid_walk(queue_[k].walk, w_idx, w_t, d2, 1);
      apply(queue_[k], w_idx, w_t, w_d2, n, 1);
    }
  }
  queued_ = 0;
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
  pass.clear_rays(points);
  return pass.report();
}

}  // namespace coexplore
