#include "coexplore/map/scan_integrator.h"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/map/voxel_traversal.h"

namespace coexplore {

void ScanOptions::validate() const {
  model.validate();
  if (!(max_range > 0.0 && std::isfinite(max_range))) {
    throw std::invalid_argument(fmt::format("max_range must be positive, got {}", max_range));
  }
  if (update_distance && !(distance_max > 0.0 && std::isfinite(distance_max))) {
    throw std::invalid_argument(fmt::format("distance_max must be positive, got {}", distance_max));
  }
}

ScanIntegrator::ScanIntegrator(const GridGeometry& geometry) : mark_(geometry.num_cells(), 0) {}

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
  if (static_cast<int64_t>(mark_.size()) != g.num_cells()) {
    throw std::invalid_argument(fmt::format("ScanIntegrator built for {} cells used with a grid of {}",
                                            mark_.size(), g.num_cells()));
  }
  if (!origin.allFinite()) {
    throw std::invalid_argument(fmt::format("scan origin is not finite, got ({}, {}, {})", origin.x(),
                                            origin.y(), origin.z()));
  }
  options.validate();
  begin_scan();
  const uint32_t touched = scan_ << 1;
  const uint32_t hit_mark = touched | 1u;
  const float l_hit = options.model.l_hit(), l_miss = options.model.l_miss();
  const float l_min = options.model.l_min(), l_max = options.model.l_max();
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
      grid.add_log_odds(idx, l_hit, l_min, l_max);
      ++report.cells_hit;
    }
  }

  // Pass 2: misses along every ray, and the distance update along hit rays.
  // The walk to a point always ends in floor(point) (see traverse_segment), so
  // "every visited cell but the last" is exactly OctoMap's computeRayKeys set.
  // The end cell of a hit ray carries this scan's hit mark and is skipped by
  // the mark test; the end cell of a truncated ray is skipped by index.
  const double res = g.resolution();
  const bool dist = options.update_distance;
  int64_t missed = 0;
  auto miss = [&](int64_t idx) {
    if ((mark_[idx] >> 1) != scan_) {
      mark_[idx] = touched;
      grid.add_log_odds(idx, l_miss, l_min, l_max);
      ++missed;
    }
  };
  for (size_t k = 0; k < points.size(); ++k) {
    if (hit_cell_[k] == -2) continue;
    const Eigen::Vector3d p = points[k].cast<double>();
    const Eigen::Vector3d ray = p - origin;
    const double range = ray.norm();
    const int64_t hit = hit_cell_[k];
    if (hit >= 0) {
      const CellIndex hc = g.cell_of(p);
      auto lower = [&](const CellIndex& c, int64_t idx) {
        grid.lower_distance(idx, static_cast<float>(res * (c - hc).cast<double>().norm()));
      };
      traverse_segment(g, origin, p, [&](const CellIndex& c, int64_t idx, double, double) {
        miss(idx);
        if (dist) lower(c, idx);
        return true;
      });
      if (dist && range > 0.0) {
        // Eq. 1 behind the hit: extend the ray by distance_max.
        const Eigen::Vector3d end = p + ray * (options.distance_max / range);
        traverse_segment(g, p, end, [&](const CellIndex& c, int64_t idx, double, double) {
          lower(c, idx);
          return true;
        });
      }
    } else {
      // No return (or a return outside the map): clear up to the truncated end,
      // leaving the cell that holds the truncated end point itself.
      const Eigen::Vector3d end = range > max_range ? Eigen::Vector3d(origin + ray * (max_range / range)) : p;
      const int64_t end_idx = g.contains(end) ? g.linear(g.cell_of(end)) : -1;
      traverse_segment(g, origin, end, [&](const CellIndex&, int64_t idx, double, double) {
        if (idx != end_idx) miss(idx);
        return true;
      });
    }
  }
  report.cells_missed = missed;
  return report;
}

}  // namespace coexplore
