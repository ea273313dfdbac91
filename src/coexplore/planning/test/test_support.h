#pragma once
// Shared helpers for the planning tests: hand-built maps and objective doubles.

#include <Eigen/Geometry>
#include <functional>
#include <string_view>

#include "coexplore/map/occupancy_grid.h"
#include "coexplore/map/voxel_traversal.h"
#include "coexplore/objective/objective.h"

namespace coexplore::testing {

inline constexpr float kFreeLogOdds = -2.0f;
inline constexpr float kOccLogOdds = 2.0f;

/// Sets every cell whose centre lies in [lo, hi] to log-odds `l` (observed).
inline void fill_box(OccupancyGrid& g, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, float l) {
  const GridGeometry& geo = g.geometry();
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    const Eigen::Vector3d c = geo.center(i);
    if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) g.set_log_odds(i, l);
  }
}

/// Every cell observed free.
inline void fill_free(OccupancyGrid& g) {
  for (int64_t i = 0; i < g.num_cells(); ++i) g.set_log_odds(i, kFreeLogOdds);
}

/// Squared distance from p to the box of cell i.
inline double cell_box_distance2(const GridGeometry& geo, int64_t i, const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = geo.center(i);
  double d2 = 0;
  for (int a = 0; a < (geo.is_planar() ? 2 : 3); ++a) {
    const double d = std::max(0.0, std::fabs(p[a] - c[a]) - 0.5 * geo.resolution());
    d2 += d * d;
  }
  return d2;
}

/// Score = an arbitrary function of the viewpoint.
class FunctionObjective : public Objective {
 public:
  explicit FunctionObjective(std::function<double(const Eigen::Isometry3d&)> f) : f_(std::move(f)) {}
  std::string_view name() const override { return "function"; }
  double score(const OccupancyGrid&, const Eigen::Isometry3d& pose) const override { return f_(pose); }

 private:
  std::function<double(const Eigen::Isometry3d&)> f_;
};

/// A stand-in information objective: the number of unknown cells a fan of
/// rays (camera frame, z forward) reaches before the first occupied cell.
class UnknownCountObjective : public Objective {
 public:
  explicit UnknownCountObjective(double range = 5.0) : range_(range) {}
  std::string_view name() const override { return "unknown_count"; }
  double score(const OccupancyGrid& map, const Eigen::Isometry3d& pose) const override {
    const GridGeometry& g = map.geometry();
    double n = 0;
    for (int iu = -6; iu <= 6; ++iu)
      for (int iv = -3; iv <= 3; ++iv) {
        const Eigen::Vector3d dir = Eigen::Vector3d(iu * 0.12, iv * 0.12, 1.0).normalized();
        const Eigen::Vector3d end = pose * (range_ * dir);
        traverse_segment(g, pose.translation(), end, [&](const CellIndex&, int64_t i, double, double) {
          if (map.state(i) == CellState::kOccupied) return false;
          if (map.state(i) == CellState::kUnknown) n += 1;
          return true;
        });
      }
    return n;
  }

 private:
  double range_;
};

}  // namespace coexplore::testing
