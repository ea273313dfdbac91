#include "coexplore/map/scan_integrator.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/map/voxel_traversal.h"

namespace coexplore {
namespace {

// traverse_segment specialised to a segment with both ends inside the grid:
// the same arithmetic and tie-breaking (so the same cells in the same order),
// but no clipping and no bounds checks, since every cell lies between the two
// end cells. Each axis steps exactly |last - first| times. The visitor gets
// the linear index, the cell's integer offset from `ref` and the fraction of
// the segment at which the walk enters the cell.
template <class F>
inline void walk_inside(const GridGeometry& g, const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                        const CellIndex& ref, F&& f) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d d = end - start;
  const CellIndex c = g.cell_of(start);
  const CellIndex last = g.cell_of(end);
  const double res = g.resolution();
  const auto strides = g.strides();
  double t_max[3], t_delta[3];
  int64_t idx_step[3];
  int off[3], step[3], left[3];
  int remaining = 0;
  for (int a = 0; a < 3; ++a) {
    off[a] = c[a] - ref[a];
    left[a] = std::abs(last[a] - c[a]);
    remaining += left[a];
    if (d[a] > 0.0) {
      step[a] = 1;
      t_max[a] = (g.min()[a] + (c[a] + 1) * res - start[a]) / d[a];
      t_delta[a] = res / d[a];
    } else if (d[a] < 0.0) {
      step[a] = -1;
      t_max[a] = (g.min()[a] + c[a] * res - start[a]) / d[a];
      t_delta[a] = -res / d[a];
    } else {
      step[a] = 0;
      t_max[a] = kInf;
      t_delta[a] = kInf;
    }
    if (left[a] == 0) t_max[a] = kInf;
    idx_step[a] = step[a] * strides[a];
  }
  int64_t idx = g.linear(c);
  f(idx, static_cast<const int*>(off), 0.0);
  // Scalars, and the axis choice as conditional moves: the choice is
  // unpredictable, so a branch per step costs more than computing all three.
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const double dx = t_delta[0], dy = t_delta[1], dz = t_delta[2];
  int lx = left[0], ly = left[1], lz = left[2];
  for (; remaining > 0; --remaining) {
    // The same choice as traverse_segment: (x < y) ? (x < z ? x : z) : (y < z ? y : z).
    const bool xy = tx < ty;
    const bool ax = xy & (tx < tz);
    const bool ay = !xy & (ty < tz);
    const bool az = !(ax | ay);
    const double t_enter = ax ? tx : ay ? ty : tz;
    if (t_enter == kInf) return;  // as traverse_segment (denormal directions only)
    idx += ax ? idx_step[0] : ay ? idx_step[1] : idx_step[2];
    off[0] += ax ? step[0] : 0;
    off[1] += ay ? step[1] : 0;
    off[2] += az ? step[2] : 0;
    lx -= ax;
    ly -= ay;
    lz -= az;
    tx = ax ? (lx == 0 ? kInf : tx + dx) : tx;
    ty = ay ? (ly == 0 ? kInf : ty + dy) : ty;
    tz = az ? (lz == 0 ? kInf : tz + dz) : tz;
    f(idx, static_cast<const int*>(off), t_enter);
  }
}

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

ScanIntegrator::ScanIntegrator(const GridGeometry& geometry) : mark_(geometry.num_cells(), 0) {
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
      grid.add_log_odds(idx, l_miss, l_min, l_max);
      ++missed;
    }
  };
  const float* table = dist_table_.data();
  float* distance = grid.distance_data_mut();
  auto lower_at = [&](int64_t idx, int d2) {
    const float dd = table[d2];
    if (dd < distance[idx]) distance[idx] = dd;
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
      // distance. "Before" ends at the hit cell, or at the hit point's
      // fraction of the segment should rounding step past that cell.
      const CellIndex hc = g.cell_of(p);
      const double k = options.distance_max / range;
      const Eigen::Vector3d end = p + ray * k;
      double t_hit = 1.0 / (1.0 + k);
      bool before = true;
      auto visit = [&](int64_t idx, int d2, double t_enter) {
        if (before && (idx == hit || t_enter >= t_hit)) before = false;
        if (before) miss(idx);
        lower_at(idx, d2);
      };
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
        walk_inside(g, origin, stop, hc, [&](int64_t idx, const int* o, double t) {
          visit(idx, o[0] * o[0] + o[1] * o[1] + o[2] * o[2], t);
        });
      } else {
        traverse_segment(g, origin, end, [&](const CellIndex& c, int64_t idx, double t, double) {
          visit(idx, static_cast<int>((c - hc).squaredNorm()), t);
          return true;
        });
      }
    } else if (hit >= 0) {
      if (dist) lower_at(hit, 0);  // a zero-length ray: its cell is the hit
      if (origin_inside) {
        walk_inside(g, origin, p, CellIndex::Zero(), [&](int64_t idx, const int*, double) { miss(idx); });
      } else {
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
        walk_inside(g, origin, end, CellIndex::Zero(), [&](int64_t idx, const int*, double) {
          if (idx != end_idx) miss(idx);
        });
      } else {
        traverse_segment(g, origin, end, [&](const CellIndex&, int64_t idx, double, double) {
          if (idx != end_idx) miss(idx);
          return true;
        });
      }
    }
  }
  report.cells_missed = missed;
  return report;
}

}  // namespace coexplore
