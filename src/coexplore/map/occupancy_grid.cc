#include "coexplore/map/occupancy_grid.h"

#include <fmt/format.h>

#include "coexplore/base/allocation.h"

namespace coexplore {
namespace {

// What an allocation of one value per cell holds, for its out-of-memory
// error, with what the whole map needs.
std::string cells_of(const char* what, const GridGeometry& g) {
  return fmt::format("the map's {} ({} x {} x {} cells of {} m; the map needs {:.3g} GB in all)", what, g.dims().x(),
                     g.dims().y(), g.dims().z(), g.resolution(),
                     double(g.num_cells()) * kMapBytesPerCell / 1e9);
}

}  // namespace

OccupancyGrid::OccupancyGrid(const GridGeometry& geometry, const OccupancyModel& model)
    : geom_(geometry),
      model_((model.validate(), model)),
      l_min_(model.l_min()),
      l_max_(model.l_max()),
      certain_free_(model.certain_free_log_odds()),
      certain_occupied_(model.certain_occupied_log_odds()),
      log_odds_(filled_vector(geometry.num_cells(), 0.0f, [&] { return cells_of("log-odds", geometry); })),
      flags_(filled_vector(geometry.num_cells(), uint8_t{0}, [&] { return cells_of("flags", geometry); })),
      distance_(filled_vector(geometry.num_cells(), std::numeric_limits<float>::infinity(),
                              [&] { return cells_of("distances", geometry); })),
      map_entropy_(static_cast<double>(geometry.num_cells())) {}

void OccupancyGrid::set_log_odds(int64_t i, float l) {
  const float old = log_odds_[i];
  flags_[i] |= kObserved;
  if (l == old) return;
  log_odds_[i] = l;
  const double dh = entropy(l) - entropy(old);
  map_entropy_ += dh;
  if (flags_[i] & kRoi) roi_entropy_ += dh;
}

void OccupancyGrid::set_roi(int64_t i, bool in_roi) {
  if (in_roi == bool(flags_[i] & kRoi)) return;
  const double h = entropy(log_odds_[i]);
  const Eigen::Matrix<int64_t, 3, 1> c = geom_.cell(i).cast<int64_t>();
  if (in_roi) {
    flags_[i] |= kRoi;
    roi_entropy_ += h;
    ++roi_cells_;
    roi_index_sum_ += c;
  } else {
    flags_[i] &= static_cast<uint8_t>(~kRoi);
    roi_entropy_ -= h;
    --roi_cells_;
    roi_index_sum_ -= c;
  }
}

std::optional<Eigen::Vector3d> OccupancyGrid::roi_centroid() const {
  if (roi_cells_ == 0) return std::nullopt;
  const Eigen::Vector3d mean_index = roi_index_sum_.cast<double>() / static_cast<double>(roi_cells_);
  return geom_.min() + (mean_index.array() + 0.5).matrix() * geom_.resolution();
}

std::pair<double, double> OccupancyGrid::recompute_entropy_bits() const {
  double map = 0.0, roi = 0.0;
  for (int64_t i = 0; i < num_cells(); ++i) {
    const double h = binary_entropy_log_odds(log_odds_[i]);
    map += h;
    if (flags_[i] & kRoi) roi += h;
  }
  return {map, roi};
}

MapCounts OccupancyGrid::counts() const {
  MapCounts c;
  for (int64_t i = 0; i < num_cells(); ++i) {
    switch (state(i)) {
      case CellState::kUnknown: ++c.unknown; break;
      case CellState::kFree: ++c.free; break;
      case CellState::kOccupied: ++c.occupied; break;
    }
    if (flags_[i] & kRoi) ++c.roi;
  }
  return c;
}

}  // namespace coexplore
