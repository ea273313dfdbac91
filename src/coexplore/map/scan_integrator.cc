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

ScanReport ScanIntegrator::integrate(OccupancyGrid& grid, const Eigen::Vector3d& origin,
                                     std::span<const Eigen::Vector3f> points,
                                     const ScanOptions& options) {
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
  begin_scan();
  const uint32_t touched = scan_ << 1;
  const uint32_t hit_mark = touched | 1u;
  const float l_hit = options.model.l_hit(), l_miss = options.model.l_miss();
  const double max_range = options.max_range;
  ScanReport report;

  // Pass 1: hits. Done first so that a miss from another ray cannot pre-empt a hit.
  hit_cell_.assign(points.size(), -1);
  for (size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d p = points[k].cast<double>();
    if (!p.allFinite()) {
      ++report.skipped_nonfinite;
      hit_cell_[k] = -2;
      continue;
    }
    ++report.rays;
    if ((p - origin).norm() > max_range) {
      ++report.no_return;
      continue;
    }
    if (!g.contains(p)) continue;  // a return outside the bounded map: clear up to the border
    const int64_t idx = g.linear(g.cell_of(p));
    hit_cell_[k] = idx;
    ++report.hits;
    if (mark_[idx] != hit_mark) {
      mark_[idx] = hit_mark;
      grid.add_log_odds(idx, l_hit);
      ++report.cells_hit;
    }
  }

  // Pass 2: misses along every ray, and the distance update along hit rays
  // (one walk per ray: the setup of a second walk behind the hit cost ~8%).
  // The walk to a point always ends in floor(point) (see traverse_segment), so
  // "every visited cell but the last" is exactly OctoMap's computeRayKeys set.
  // The end cell of a hit ray carries this scan's hit mark and is skipped by
  // the mark test; the end cell of a truncated ray is skipped by index.
  const bool dist = options.update_distance;
  int64_t missed = 0;
  auto miss = [&](int64_t idx) {
    if ((mark_[idx] >> 1) != scan_) {
      mark_[idx] = touched;
      grid.add_log_odds(idx, l_miss);
      ++missed;
    }
  };
  const float* table = dist_table_.data();
  float* distance = grid.distance_data_mut();
  auto lower_at = [table, distance](int64_t idx, int d2) {
    float& d = distance[idx];
    d = std::min(d, table[d2]);
  };
  // Walks with both ends inside the grid are queued and run four at a time
  // (run_grid_walks4), then applied in ray order; a ray that needs the
  // clipping walk flushes the queue first, so every miss lands in the same
  // order as one ray after the other (the entropy sums see the same sequence).
  enum class Use : uint8_t { kHitAndDistance, kHit, kClear };
  struct Queued {
    GridWalk walk;
    Use use;
    int64_t cell;  // the hit cell (kHitAndDistance) or the truncated end cell (kClear)
    double t_hit;  // kHitAndDistance: the hit point's fraction of the walk
  };
  Queued queue[4];
  size_t queued = 0;
  int64_t* const w_idx = walk_idx_.data();
  double* const w_t = walk_t_.data();
  double* const w_d2 = walk_d2_.data();
  auto apply = [&](const Queued& q, const int64_t* idx, const double* t, const double* d2, size_t n,
                   size_t stride) {
    if (q.use == Use::kHitAndDistance) {
      // The cells before the hit cell are misses ("before" ends at the hit
      // cell, or at the hit point's fraction should rounding step past it);
      // every cell of the extended ray gets the distance.
      for (size_t i = 0; i < n && idx[i * stride] != q.cell && t[i * stride] < q.t_hit; ++i) {
        miss(idx[i * stride]);
      }
      for (size_t i = 0; i < n; ++i) lower_at(idx[i * stride], static_cast<int>(d2[i * stride]));
    } else if (q.use == Use::kHit) {
      // The hit cell carries this scan's hit mark: the miss test skips it.
      for (size_t i = 0; i < n; ++i) miss(idx[i * stride]);
    } else {
      for (size_t i = 0; i < n; ++i) {
        if (idx[i * stride] != q.cell) miss(idx[i * stride]);
      }
    }
  };
  auto flush = [&] {
    if (queued == 4) {
      const GridWalk* const w[4] = {&queue[0].walk, &queue[1].walk, &queue[2].walk, &queue[3].walk};
      size_t count[4];
      run_grid_walks4(w, w_idx, w_t, dist ? w_d2 : nullptr, count);
      for (size_t k = 0; k < 4; ++k) apply(queue[k], w_idx + k, w_t + k, w_d2 + k, count[k], 4);
    } else {
      for (size_t k = 0; k < queued; ++k) {
        const size_t n = run_grid_walk(queue[k].walk, w_idx, w_t, dist ? w_d2 : nullptr, 1);
        apply(queue[k], w_idx, w_t, w_d2, n, 1);
      }
    }
    queued = 0;
  };
  auto enqueue = [&](const Queued& q) {
    queue[queued++] = q;
    if (queued == 4) flush();
  };
  const bool origin_inside = g.contains(origin);
  for (size_t k = 0; k < points.size(); ++k) {
    if (hit_cell_[k] == -2) continue;
    const Eigen::Vector3d p = points[k].cast<double>();
    const Eigen::Vector3d ray = p - origin;
    const double range = ray.norm();
    const int64_t hit = hit_cell_[k];
    if (hit >= 0 && dist && range > 0.0) {
      // One walk from the origin to d_max behind the hit (eq. 1's extended
      // ray): the cells before the hit cell are misses, every cell gets the
      // distance.
      const CellIndex hc = g.cell_of(p);
      const double k = options.distance_max / range;
      const Eigen::Vector3d end = p + ray * k;
      double t_hit = 1.0 / (1.0 + k);
      // An extension leaving the grid is cut just before the border, so the
      // fast walk serves it too (t rescaled to the cut segment).
      double cut = 1.0;
      if (origin_inside && !g.contains(end)) {
        cut = exit_fraction(g, origin, end) * (1.0 - 1e-9);
        if (cut > t_hit && g.contains(Eigen::Vector3d(origin + (end - origin) * cut))) t_hit /= cut;
        else cut = 0.0;
      }
      if (origin_inside && cut > 0.0) {
        const Eigen::Vector3d stop = cut == 1.0 ? end : Eigen::Vector3d(origin + (end - origin) * cut);
        enqueue({make_grid_walk(g, origin, stop, hc), Use::kHitAndDistance, hit, t_hit});
      } else {
        flush();
        bool before = true;
        traverse_segment(g, origin, end, [&](const CellIndex& c, int64_t idx, double t, double) {
          if (before && (idx == hit || t >= t_hit)) before = false;
          if (before) miss(idx);
          lower_at(idx, static_cast<int>((c - hc).squaredNorm()));
          return true;
        });
      }
    } else if (hit >= 0) {
      if (dist) lower_at(hit, 0);  // a zero-length ray: its cell is the hit
      if (origin_inside) {
        enqueue({make_grid_walk(g, origin, p, CellIndex::Zero()), Use::kHit, hit, 0.0});
      } else {
        flush();
        traverse_segment(g, origin, p, [&](const CellIndex&, int64_t idx, double, double) {
          miss(idx);
          return true;
        });
      }
    } else {
      // No return (or a return outside the map): clear up to the truncated end,
      // leaving the cell that holds the truncated end point itself.
      const Eigen::Vector3d end = range > max_range ? Eigen::Vector3d(origin + ray * (max_range / range)) : p;
      const bool end_inside = g.contains(end);
      const int64_t end_idx = end_inside ? g.linear(g.cell_of(end)) : -1;
      if (origin_inside && end_inside) {
        enqueue({make_grid_walk(g, origin, end, CellIndex::Zero()), Use::kClear, end_idx, 0.0});
      } else {
        flush();
        traverse_segment(g, origin, end, [&](const CellIndex&, int64_t idx, double, double) {
          if (idx != end_idx) miss(idx);
          return true;
        });
      }
    }
  }
  flush();
  report.cells_missed = missed;
  return report;
}

}  // namespace coexplore
