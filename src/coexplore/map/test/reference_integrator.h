#pragma once
// A deliberately naive scan integration written straight from METHOD.md §1.2 and §3 and
// OctoMap's computeUpdate (sets of free and occupied cells, occupied removes
// free), used as the oracle for ScanIntegrator. Test-only.

#include <algorithm>
#include <cmath>
#include <set>
#include <span>
#include <vector>

#include "coexplore/map/occupancy_grid.h"
#include "coexplore/map/scan_integrator.h"
#include "coexplore/map/voxel_traversal.h"

namespace coexplore::testing {

/// Integrates one scan the naive way into `grid`.
inline void reference_integrate(OccupancyGrid& grid, const Eigen::Vector3d& origin,
                                std::span<const Eigen::Vector3f> points, const ScanOptions& o) {
  const GridGeometry& g = grid.geometry();
  std::set<int64_t> free, occupied;
  auto cells = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    std::vector<std::pair<CellIndex, int64_t>> v;
    traverse_segment(g, a, b, [&](const CellIndex& c, int64_t i, double, double) {
      v.emplace_back(c, i);
      return true;
    });
    return v;
  };
  for (const Eigen::Vector3f& pf : points) {
    const Eigen::Vector3d p = pf.cast<double>();
    if (!p.allFinite()) continue;
    const double r = (p - origin).norm();
    const bool real = r <= o.max_range;
    const Eigen::Vector3d end = real ? p : Eigen::Vector3d(origin + (p - origin) * (o.max_range / r));
    const auto ray = cells(origin, end);
    const int64_t end_cell = g.contains(end) ? g.linear(g.cell_of(end)) : -1;
    for (const auto& [c, i] : ray) {
      if (i != end_cell) free.insert(i);
    }
    if (real && end_cell >= 0) {
      occupied.insert(end_cell);
      if (o.update_distance) {
        const CellIndex hc = g.cell_of(p);
        auto lower = [&](const CellIndex& c, int64_t i) {
          grid.lower_distance(i, static_cast<float>(g.resolution() * (c - hc).cast<double>().norm()));
        };
        for (const auto& [c, i] : ray) lower(c, i);
        if (r > 0.0) {
          for (const auto& [c, i] : cells(p, p + (p - origin) * (o.distance_max / r))) lower(c, i);
        }
      }
    }
  }
  for (int64_t i : occupied) free.erase(i);
  const OccupancyModel& m = o.model;
  for (int64_t i : free) grid.add_log_odds(i, m.l_miss());
  for (int64_t i : occupied) grid.add_log_odds(i, m.l_hit());
}

}  // namespace coexplore::testing
