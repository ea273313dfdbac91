#pragma once
// The scan integrator as it stood before the fused scan walks (grid_walk.h):
// pass 1 marks the hits, pass 2 walks every ray one at a time, collects its
// cells into arrays and applies them in ray order. Kept test-only as the
// reference the library's ScanIntegrator must equal bit for bit: log-odds,
// flags, distances, both entropy sums (whose bits depend on the order of the
// updates) and the scan report. Its own oracle is the set-based
// reference_integrator.h.

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "coexplore/map/occupancy_grid.h"
#include "coexplore/map/scan_integrator.h"
#include "coexplore/map/voxel_traversal.h"
#include "coexplore/map/voxel_walk.h"

namespace coexplore::testing {

class LegacyScanIntegrator {
 public:
  explicit LegacyScanIntegrator(const GridGeometry& g)
      : mark_(g.num_cells(), 0), walk_idx_(g.dims().sum() + 1), walk_t_(walk_idx_.size()), walk_d2_(walk_idx_.size()) {
    const auto max_d2 = static_cast<size_t>(g.dims().cast<double>().squaredNorm());
    for (size_t k = 0; k <= max_d2; ++k) table_.push_back(static_cast<float>(g.resolution() * std::sqrt(double(k))));
  }

  ScanReport integrate(OccupancyGrid& grid, const Eigen::Vector3d& origin, std::span<const Eigen::Vector3f> points,
                       const ScanOptions& o) {
    grid_ = &grid;
    const GridGeometry& g = grid.geometry();
    ++scan_;
    report_ = ScanReport();
    const uint32_t touched = scan_ << 1, hit_mark = touched | 1u;
    const float l_hit = o.model.l_hit();
    l_miss_ = o.model.l_miss();
    // Pass 1: the hits.
    std::vector<int> end(points.size(), 2);  // 0 skipped, 1 hit, 2 clear
    std::vector<int64_t> hit_cell(points.size(), -1);
    for (size_t k = 0; k < points.size(); ++k) {
      const Eigen::Vector3d p = points[k].cast<double>();
      if (!p.allFinite()) {
        ++report_.skipped_nonfinite;
        end[k] = 0;
        continue;
      }
      ++report_.rays;
      if ((p - origin).norm() > o.max_range) {
        ++report_.no_return;
        continue;
      }
      if (!g.contains(p)) continue;
      const int64_t idx = g.linear(g.cell_of(p));
      end[k] = 1;
      hit_cell[k] = idx;
      ++report_.hits;
      if (mark_[idx] != hit_mark) {
        mark_[idx] = hit_mark;
        grid.add_log_odds(idx, l_hit);
        ++report_.cells_hit;
      }
    }
    // Pass 2: the misses and eq. 1, ray by ray.
    const bool inside = g.contains(origin);
    auto lower = [&](int64_t idx, int d2) {
      float& d = grid.distance_data_mut()[idx];
      d = std::min(d, table_[d2]);
    };
    for (size_t k = 0; k < points.size(); ++k) {
      const Eigen::Vector3d p = points[k].cast<double>();
      if (end[k] == 0) continue;
      if (end[k] == 1 && o.update_distance && (p - origin).norm() > 0.0) {
        const int64_t hit = hit_cell[k];
        const Eigen::Vector3d ray = p - origin;
        const CellIndex hc = g.cell_of(p);
        const double extend = o.distance_max / ray.norm();
        const Eigen::Vector3d e = p + ray * extend;
        double t_hit = 1.0 / (1.0 + extend);
        double cut = 1.0;
        if (inside && !g.contains(e)) {
          cut = exit_fraction(g, origin, e) * (1.0 - 1e-9);
          if (cut > t_hit && g.contains(Eigen::Vector3d(origin + (e - origin) * cut))) t_hit /= cut;
          else cut = 0.0;
        }
        if (inside && cut > 0.0) {
          const Eigen::Vector3d stop = cut == 1.0 ? e : Eigen::Vector3d(origin + (e - origin) * cut);
          const size_t n = walk(g, origin, stop, hc, true);
          for (size_t i = 0; i < n && walk_idx_[i] != hit && walk_t_[i] < t_hit; ++i) miss(walk_idx_[i]);
          for (size_t i = 0; i < n; ++i) lower(walk_idx_[i], static_cast<int>(walk_d2_[i]));
          continue;
        }
        bool before = true;
        traverse_segment(g, origin, e, [&](const CellIndex& c, int64_t idx, double t, double) {
          if (before && (idx == hit || t >= t_hit)) before = false;
          if (before) miss(idx);
          lower(idx, static_cast<int>((c - hc).squaredNorm()));
          return true;
        });
      } else if (end[k] == 1) {
        if (o.update_distance) lower(hit_cell[k], 0);
        if (inside) {
          const size_t n = walk(g, origin, p, CellIndex::Zero(), false);
          for (size_t i = 0; i < n; ++i) miss(walk_idx_[i]);
          continue;
        }
        traverse_segment(g, origin, p, [&](const CellIndex&, int64_t idx, double, double) {
          miss(idx);
          return true;
        });
      } else {
        const Eigen::Vector3d ray = p - origin;
        const double range = ray.norm();
        const Eigen::Vector3d e = range > o.max_range ? Eigen::Vector3d(origin + ray * (o.max_range / range)) : p;
        const bool end_inside = g.contains(e);
        const int64_t end_idx = end_inside ? g.linear(g.cell_of(e)) : -1;
        if (inside && end_inside) {
          const size_t n = walk(g, origin, e, CellIndex::Zero(), false);
          for (size_t i = 0; i < n; ++i)
            if (walk_idx_[i] != end_idx) miss(walk_idx_[i]);
          continue;
        }
        traverse_segment(g, origin, e, [&](const CellIndex&, int64_t idx, double, double) {
          if (idx != end_idx) miss(idx);
          return true;
        });
      }
    }
    return report_;
  }

 private:
  static double exit_fraction(const GridGeometry& g, const Eigen::Vector3d& start, const Eigen::Vector3d& end) {
    const Eigen::Vector3d d = end - start;
    const Eigen::Vector3d lo = g.min(), hi = g.max();
    double t = 1.0;
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0.0) t = std::min(t, (hi[a] - start[a]) / d[a]);
      if (d[a] < 0.0) t = std::min(t, (lo[a] - start[a]) / d[a]);
    }
    return t;
  }

  void miss(int64_t idx) {
    if ((mark_[idx] >> 1) != scan_) {
      mark_[idx] = scan_ << 1;
      grid_->add_log_odds(idx, l_miss_);
      ++report_.cells_missed;
    }
  }

  // The steered walk from start to end (both inside g) into the arrays: its
  // cells, their entry fractions and squared offsets from ref.
  size_t walk(const GridGeometry& g, const Eigen::Vector3d& start, const Eigen::Vector3d& end, const CellIndex& ref,
              bool offsets) {
    const CellIndex last = g.cell_of(end);
    const VoxelWalk w = begin_voxel_walk(g, g.cell_of(start), start, end - start, &last, ref);
    const VoxelWalk* const one[1] = {&w};
    walk::Lanes<double> lanes = walk::load_lanes<double>(one);
    auto emit = [&](size_t n, const walk::Lanes<double>& l, double) {
      walk_idx_[n] = l.idx;
      walk_t_[n] = l.t_enter;
      walk_d2_[n] = l.ox * l.ox + l.oy * l.oy + l.oz * l.oz;
    };
    const double inf = std::numeric_limits<double>::infinity();
    return static_cast<size_t>(offsets ? walk::run<true, true>(lanes, -1, inf, emit)
                                       : walk::run<true, false>(lanes, -1, inf, emit));
  }

  OccupancyGrid* grid_ = nullptr;
  std::vector<uint32_t> mark_;
  std::vector<int64_t> walk_idx_;
  std::vector<double> walk_t_, walk_d2_;
  std::vector<float> table_;
  ScanReport report_;
  float l_miss_ = 0.0f;
  uint32_t scan_ = 0;
};

}  // namespace coexplore::testing
