// coexplore.Map: read-only numpy views of the shared map and its geometry.
//
// Memory layout: the grid stores cell (ix, iy, iz) at linear index
// ix + nx * (iy + ny * iz) (GridGeometry::linear), x fastest. The views have
// shape (nx, ny, nz) and strides (s, s * nx, s * nx * ny) for an item of s
// bytes: Fortran order, so view[ix, iy, iz] is that cell and
// view.ravel(order="F") is the C++ array.
#include <fmt/format.h>

#include <stdexcept>

#include "coexplore/base/allocation.h"
#include "coexplore/objective/objective.h"
#include "coexplore/python/bindings.h"

namespace coexplore::python {

MapData::MapData(const Explorer& explorer, std::mutex& mutex)
    : grid_(&explorer.map()),
      explorer_(&explorer),
      config_(explorer.config()),
      keeps_distance_(config_.always_update_distance || explorer.objective().reads_distance()),
      mutex_(&mutex),
      roi_(filled_vector(static_cast<size_t>(explorer.map().num_cells()), uint8_t{0}, "Map.roi's copy of the flags")) {}

MapData::MapData(std::unique_ptr<OccupancyGrid> grid, ExplorerConfig config, const std::string& objective,
                 nlohmann::json stats)
    : owned_(std::move(grid)),
      grid_(owned_.get()),
      config_(std::move(config)),
      keeps_distance_(config_.always_update_distance ||
                      make_objective(objective, config_.objective, config_.map.robot.camera, grid_->geometry())
                          ->reads_distance()),
      own_mutex_(std::make_unique<std::mutex>()),
      mutex_(own_mutex_.get()),
      roi_(filled_vector(static_cast<size_t>(grid_->num_cells()), uint8_t{0}, "Map.roi's copy of the flags")),
      final_stats_(std::move(stats)) {
  copy_roi();
}

void MapData::copy_roi() {
  for (int64_t i = 0; i < grid_->num_cells(); ++i) roi_[static_cast<size_t>(i)] = grid_->roi(i) ? 1 : 0;
}

void MapData::sync_roi() {
  if (!explorer_ || explorer_->roi_views().size() == roi_views_copied_) return;
  copy_roi();
  roi_views_copied_ = explorer_->roi_views().size();
}

nlohmann::json MapData::stats() const { return explorer_ ? explorer_->stats() : final_stats_; }

namespace {

// A (3,) or (N, 3) array of numbers: its rows as doubles, and a way to answer
// in its shape. Converted with the GIL; each query then runs over the rows
// without it (a million rows take about a second).
class Rows {
 public:
  Rows(py::object obj, const char* what) : in_(as_array(obj, what)) {
    const char kind = in_.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u') {
      throw std::invalid_argument(fmt::format("{}: expected an array of numbers", what));
    }
    single_ = in_.ndim() == 1;
    if (!((single_ && in_.shape(0) == 3) || (in_.ndim() == 2 && in_.shape(1) == 3))) {
      throw std::invalid_argument(fmt::format("{}: expected shape (3,) or (N, 3)", what));
    }
    in_ = c_array<double>(in_, what);
    n_ = single_ ? 1 : static_cast<size_t>(in_.shape(0));
  }
  size_t size() const { return n_; }
  Eigen::Vector3d operator[](size_t i) const { return Eigen::Vector3d(static_cast<const double*>(in_.data()) + 3 * i); }

  /// f(i, out + 3 i) for every row without the GIL, into a T array of the input's shape.
  template <class T, class F>
  py::array map(F&& f) const {
    py::array_t<T> out = single_ ? py::array_t<T>(3) : py::array_t<T>({py::ssize_t(n_), py::ssize_t(3)});
    T* o = out.mutable_data();
    {
      py::gil_scoped_release release;
      for (size_t i = 0; i < n_; ++i) f(i, o + 3 * i);
    }
    return out;
  }
  /// Whether each row passes `test`, without the GIL: a bool, or a bool array for (N, 3).
  template <class F>
  py::object test(F&& test) const {
    py::array_t<bool> out(static_cast<py::ssize_t>(n_));
    bool* o = out.mutable_data();
    {
      py::gil_scoped_release release;
      for (size_t i = 0; i < n_; ++i) o[i] = test((*this)[i]);
    }
    return single_ ? py::object(py::bool_(o[0])) : py::object(out);
  }

 private:
  py::array in_;
  bool single_ = false;
  size_t n_ = 0;
};

const MapData& data(py::object self) { return self.cast<const MapData&>(); }

}  // namespace

void bind_map(py::module_& m) {
  py::class_<MapData, std::shared_ptr<MapData>>(
      m, "Map",
      "The shared occupancy map: a dense grid of nx x ny x nz cubic cells. The arrays log_odds, roi and "
      "distance are read-only views of shape (nx, ny, nz) (log_odds and distance of the grid's own arrays, "
      "roi of a byte-per-cell mirror; they change as frames are fused) in the "
      "grid's storage order: x fastest, strides (s, s*nx, s*nx*ny) bytes (Fortran order), so a[ix, iy, iz] is "
      "cell (ix, iy, iz) and a.ravel(order='F') is the C++ array. A view keeps its map (and its Explorer) alive. "
      "A view read while another thread fuses a frame sees the frame half fused; the methods wait for it.")
      .def_property_readonly(
          "log_odds", [](py::object self) { return grid_view(data(self).grid().log_odds_data(), data(self).grid().geometry().dims(), self); },
          "float32 occupancy log-odds per cell (0 = unknown or p = 0.5), clamped to the robot model's bounds.")
      .def_property_readonly(
          "roi",
          [](py::object self) {
            return grid_view(reinterpret_cast<const bool*>(data(self).roi_data()), data(self).grid().geometry().dims(), self);
          },
          "bool ROI flag per cell: in the union of the human views' frusta. A view of a byte-per-cell copy of "
          "the grid's ROI bit, refreshed in place by every human view (the only input that changes the ROI).")
      .def_property_readonly(
          "distance", [](py::object self) { return grid_view(data(self).grid().distance_data(), data(self).grid().geometry().dims(), self); },
          "float32 distance (m) from the cell centre to the nearest hit cell seen along a ray (eq. 1); inf "
          "where none was. Kept only by an engine whose objective reads it (OAVI) or with "
          "always_update_distance; otherwise all inf.")
      .def(
          "state",
          [](const MapData& d) {
            const std::vector<uint8_t> codes = d.locked([&] {
              std::vector<uint8_t> c =
                  filled_vector(static_cast<size_t>(d.grid().num_cells()), uint8_t{0}, "Map.state()");
              for (int64_t i = 0; i < d.grid().num_cells(); ++i) c[i] = static_cast<uint8_t>(d.grid().state(i));
              return c;
            });
            return grid_array(codes, d.grid().geometry().dims());
          },
          "A fresh uint8 (nx, ny, nz) array of cell codes: 0 unknown, 1 free, 2 occupied (log-odds >= 0).")
      .def(
          "stats",
          [](const MapData& d) { return to_python(d.locked([&] { return d.stats(); })); },
          "The engine's stats.json as a dict, the file Explorer.save and `coexplore map` write (`coexplore "
          "replay` adds its replay section): cell counts (unknown, free, occupied, roi, roi_*), "
          "map_entropy_bits, roi_entropy_bits, grid, objective, human_views and robot_frames (frames, points, "
          "rays, hits, no_return), observations (views + frames fused), skipped_nonfinite and plans; for a "
          "finished trial's map, as its engine left them.")
      .def_property_readonly("shape", [](const MapData& d) {
            const CellIndex& n = d.grid().geometry().dims();
            return py::make_tuple(n.x(), n.y(), n.z());
          }, "(nx, ny, nz).")
      .def_property_readonly("num_cells", [](const MapData& d) { return d.grid().num_cells(); }, "nx * ny * nz.")
      .def_property_readonly("resolution", [](const MapData& d) { return d.grid().geometry().resolution(); },
                             "Cell edge (m).")
      .def_property_readonly("origin", [](const MapData& d) {
            return vec3_array(d.grid().geometry().min());
          }, "The grid's lower corner (m): cell (0, 0, 0) spans origin .. origin + resolution.")
      .def_property_readonly("map_entropy_bits",
                             [](const MapData& d) { return d.locked([&] { return d.grid().map_entropy_bits(); }); },
                             "Sum of the cells' binary entropies (bits; an unknown cell counts 1).")
      .def_property_readonly("roi_entropy_bits",
                             [](const MapData& d) { return d.locked([&] { return d.grid().roi_entropy_bits(); }); },
                             "The same sum over the ROI cells.")
      .def_property_readonly("config", [](const MapData& d) { return FrozenConfig{d.config()}; },
                             "The Config the map was built with, as a read-only FrozenConfig (score_viewpoints "
                             "scores with its objective settings).")
      .def(
          "contains",
          [](const MapData& d, py::object points) {
            const GridGeometry& g = d.grid().geometry();
            return Rows(points, "contains: points").test([&](const Eigen::Vector3d& p) { return g.contains(p); });
          },
          py::arg("points"), "Whether each world point (m) lies inside the grid box: a bool, or a bool array for (N, 3).")
      .def(
          "world_to_cell",
          [](const MapData& d, py::object points) {
            const Rows rows(points, "world_to_cell: points");
            const GridGeometry& g = d.grid().geometry();
            return rows.map<int64_t>([&](size_t i, int64_t* out) {
              const Eigen::Vector3d p = rows[i];
              if (!g.contains(p)) {
                throw std::invalid_argument(
                    fmt::format("world_to_cell: point {} ({}, {}, {}) lies outside the map", i, p.x(), p.y(), p.z()));
              }
              const CellIndex c = g.cell_of(p);
              for (int k = 0; k < 3; ++k) out[k] = c[k];
            });
          },
          py::arg("points"),
          "The (ix, iy, iz) cell of each world point (m), int64, shape (3,) or (N, 3) like the input (floor "
          "convention: a point on a face belongs to the upper cell). ValueError for a point outside the map.")
      .def(
          "cell_to_world",
          [](const MapData& d, py::object cells) {
            const Rows rows(cells, "cell_to_world: cells");
            const GridGeometry& g = d.grid().geometry();
            return rows.map<double>([&](size_t i, double* out) {
              const Eigen::Array3d r = rows[i].array();
              if (!((r >= 0).all() && (r < g.dims().cast<double>().array()).all() && (r == r.floor()).all())) {
                throw std::invalid_argument(fmt::format("cell_to_world: cell {} ({}, {}, {}) is not a cell of the {}x{}x{} map", i,
                                                        r.x(), r.y(), r.z(), g.dims().x(), g.dims().y(), g.dims().z()));
              }
              const Eigen::Vector3d c = g.center(CellIndex(r.cast<int>()));
              std::copy(c.data(), c.data() + 3, out);
            });
          },
          py::arg("cells"),
          "The world centre (m) of each (ix, iy, iz) cell, float64, shape (3,) or (N, 3) like the input. "
          "ValueError for an index outside the grid.")
      .def("__repr__", [](const MapData& d) {
        const GridGeometry& g = d.grid().geometry();
        return fmt::format("Map({}x{}x{} cells of {} m from ({}, {}, {}))", g.dims().x(), g.dims().y(), g.dims().z(),
                           g.resolution(), g.min().x(), g.min().y(), g.min().z());
      });
}

}  // namespace coexplore::python
