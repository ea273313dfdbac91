#include "coexplore/planning/collision_checker.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coexplore {

void CollisionConfig::validate() const {
  if (!(robot_radius > 0.0) || !std::isfinite(robot_radius))
    throw std::invalid_argument(
        fmt::format("collision.robot_radius must be positive, got {}", robot_radius));
  if (!(safety_margin >= 0.0) || !std::isfinite(safety_margin))
    throw std::invalid_argument(
        fmt::format("collision.safety_margin must be finite and >= 0 (m), got {}", safety_margin));
}

const char* to_string(CollisionReason reason) {
  switch (reason) {
    case CollisionReason::kNone: return "none";
    case CollisionReason::kOccupied: return "occupied";
    case CollisionReason::kUnknown: return "unknown";
    case CollisionReason::kOutOfBounds: return "out_of_bounds";
    case CollisionReason::kVerticalInPlanarMap: return "vertical_in_planar_map";
  }
  return "?";
}

CollisionChecker::CollisionChecker(const GridGeometry& geometry, const CollisionConfig& config)
    : geom_(geometry), config_(config) {
  config_.validate();
  const double res = geom_.resolution();
  // Samples are at most s = res / 2 apart. Any point of the straight segment
  // between two samples is within s / 2 of one of them, so if both samples
  // clear every obstacle point by sqrt(r^2 + (s/2)^2), the whole segment
  // clears it by r. 1 mm more covers the arc's sagitta (< 1 mm at the
  // primitives' curvatures) and rounding. Without it a sphere could graze a
  // wall whose face lies on a cell boundary (seen in single_wall). The
  // margin is added on top, so it too holds between samples.
  checked_radius_ = std::sqrt(config_.robot_radius * config_.robot_radius + 0.0625 * res * res) + 1e-3 +
                    config_.safety_margin;
  const double r = checked_radius_;
  // A sphere wider than the map fits nowhere (and would build a huge stencil).
  const double span = (geom_.max() - geom_.min()).maxCoeff();
  if (!(2.0 * r < span))
    throw std::invalid_argument(fmt::format(
        "collision: robot_radius + safety_margin ({} m, checked as {:.3f} m) does not fit in the {} m map",
        config_.robot_radius + config_.safety_margin, r, span));
  // A centre anywhere in cell 0 is at least (|d| - 1) * res from cell d along
  // each axis, so these offsets are all the cells the sphere can touch.
  const int k = static_cast<int>(std::ceil(r / res)) + 1;
  const int kz = geom_.is_planar() ? 0 : k;
  const auto strides = geom_.strides();
  for (int dz = -kz; dz <= kz; ++dz)
    for (int dy = -k; dy <= k; ++dy)
      for (int dx = -k; dx <= k; ++dx) {
        double g2 = 0.0;
        for (int d : {dx, dy, dz}) {
          const double gap = std::max(0, std::abs(d) - 1) * res;
          g2 += gap * gap;
        }
        if (g2 > r * r) continue;
        stencil_.emplace_back(dx, dy, dz);
        stencil_linear_.push_back(dx * strides[0] + dy * strides[1] + dz * strides[2]);
        reach_ = std::max({reach_, std::abs(dx), std::abs(dy), std::abs(dz)});
      }
}

double CollisionChecker::effective_spacing(double step) const {
  return std::min(step, 0.5 * geom_.resolution());
}

double CollisionChecker::box_distance2(const Eigen::Vector3d& p, const CellIndex& c) const {
  const double res = geom_.resolution();
  const int axes = geom_.is_planar() ? 2 : 3;
  double d2 = 0.0;
  for (int a = 0; a < axes; ++a) {
    const double lo = geom_.min()[a] + c[a] * res;
    const double d = std::max({lo - p[a], 0.0, p[a] - (lo + res)});
    d2 += d * d;
  }
  return d2;
}

std::vector<CellIndex> CollisionChecker::cells_within(const Eigen::Vector3d& p, double r) const {
  CellIndex c = geom_.cell_of(p);
  if (geom_.is_planar()) c.z() = 0;
  std::vector<CellIndex> out;
  for (const CellIndex& d : stencil_)
    if (box_distance2(p, c + d) <= r * r) out.push_back(c + d);
  return out;
}

std::vector<CellIndex> CollisionChecker::footprint(const Eigen::Vector3d& p) const {
  return cells_within(p, checked_radius_);
}

StartExemption CollisionChecker::start_exemption(const Eigen::Vector3d& p) const {
  StartExemption e;
  e.body = cells_within(p, body_radius());
  for (const CellIndex& c : footprint(p)) {
    if (std::find(e.body.begin(), e.body.end(), c) != e.body.end()) continue;
    e.margin.push_back(c);
    e.margin_distance2.push_back(box_distance2(p, c));
  }
  return e;
}

void CollisionChecker::validate_start(const OccupancyGrid& map, const Eigen::Vector3d& p) const {
  Eigen::Vector3d q = p;
  if (geom_.is_planar()) q.z() = geom_.min().z() + 0.5 * geom_.resolution();
  if (!p.allFinite() || !geom_.contains(q))
    throw std::invalid_argument(fmt::format(
        "start position ({}, {}, {}) is outside the map [{}, {}, {}]-[{}, {}, {}]", p.x(), p.y(),
        p.z(), geom_.min().x(), geom_.min().y(), geom_.min().z(), geom_.max().x(), geom_.max().y(),
        geom_.max().z()));
  const CellIndex c = geom_.cell_of(q);
  if (map.state(geom_.linear(c)) == CellState::kOccupied)
    throw std::invalid_argument(fmt::format(
        "start position ({}, {}, {}) is inside an obstacle: cell ({}, {}, {}) is occupied", p.x(),
        p.y(), p.z(), c.x(), c.y(), c.z()));
}

CollisionResult CollisionChecker::check_samples(const OccupancyGrid& map,
                                                std::span<const Eigen::Vector3d> samples,
                                                const StartExemption& exempt) const {
  const double r2_occupied = checked_radius_ * checked_radius_;
  const double r2_other = body_radius() * body_radius();  // unknown cells, outside the map
  const bool unknown_blocks = config_.unknown == UnknownPolicy::kBlocked;
  const CellIndex& dims = geom_.dims();
  const bool planar = geom_.is_planar();
  // Body cells are free; a margin cell blocks a sample closer to it than the
  // start (those stay further than the body radius, so r is kept clear).
  auto is_exempt = [&](const CellIndex& c, double d2) {
    if (std::find(exempt.body.begin(), exempt.body.end(), c) != exempt.body.end()) return true;
    const auto m = std::find(exempt.margin.begin(), exempt.margin.end(), c);
    return m != exempt.margin.end() && d2 >= exempt.margin_distance2[m - exempt.margin.begin()];
  };
  CollisionResult res;
  for (size_t s = 0; s < samples.size(); ++s) {
    const Eigen::Vector3d& p = samples[s];
    CellIndex c = geom_.cell_of(p);
    if (planar) c.z() = 0;
    // Away from the grid's faces every stencil cell is inside: skip the bounds checks.
    const bool fast = c.x() >= reach_ && c.y() >= reach_ && c.x() < dims.x() - reach_ &&
                      c.y() < dims.y() - reach_ &&
                      (planar || (c.z() >= reach_ && c.z() < dims.z() - reach_));
    const int64_t base = fast ? geom_.linear(c) : 0;
    for (size_t k = 0; k < stencil_.size(); ++k) {
      CollisionReason why = CollisionReason::kNone;
      const CellIndex cell = c + stencil_[k];
      int64_t i;
      if (fast) {
        i = base + stencil_linear_[k];
      } else if (geom_.contains(cell)) {
        i = geom_.linear(cell);
      } else {
        i = -1;
        why = CollisionReason::kOutOfBounds;
      }
      if (i >= 0) {
        const CellState state = map.state(i);
        if (state == CellState::kUnknown) {
          if (unknown_blocks) why = CollisionReason::kUnknown;
        } else if (state == CellState::kOccupied) {
          why = CollisionReason::kOccupied;
        }
      }
      if (why == CollisionReason::kNone) continue;
      const double d2 = box_distance2(p, cell);
      if (d2 > (why == CollisionReason::kOccupied ? r2_occupied : r2_other)) continue;
      if (is_exempt(cell, d2)) continue;
      res.reason = why;
      res.sample = static_cast<int>(s);
      res.cell = cell;
      return res;
    }
  }
  return res;
}

CollisionResult CollisionChecker::check(const OccupancyGrid& map, const MotionPrimitive& primitive,
                                        double step) const {
  if (!(map.geometry() == geom_))
    throw std::invalid_argument("collision check: the map's geometry differs from the checker's");
  const double spacing = effective_spacing(step);
  if (geom_.is_planar() && (primitive.command().v_z != 0.0 || primitive.start().v_z != 0.0 ||
                            primitive.start().a_z != 0.0)) {
    CollisionResult r;
    r.reason = CollisionReason::kVerticalInPlanarMap;
    r.sample = 0;
    r.time = 0.0;
    return r;
  }
  const std::vector<double> times = primitive.sample_times(spacing);
  const std::vector<Eigen::Vector3d> samples = primitive.sample_positions(spacing);
  StartExemption exempt;
  if (config_.start_footprint_free) exempt = start_exemption(primitive.start().position);
  CollisionResult r = check_samples(map, samples, exempt);
  if (!r.feasible()) r.time = times[r.sample];
  return r;
}

}  // namespace coexplore
