#pragma once
// What the binding's files share: the numpy conversions (every argument check
// raises ValueError through std::invalid_argument), the Python-side objects
// that own engine state (Engine, MapData, PyCamera) and one bind_* function
// per file. The binding is a client of the engine: it only converts and
// forwards.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Geometry>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "coexplore/engine/explorer.h"
#include "coexplore/engine/explorer_config.h"
#include "coexplore/sensor/depth_camera.h"

namespace coexplore::python {

namespace py = pybind11;

/// Runs f() with the GIL released and `mutex` held, and returns its result
/// (a C++ value: f must touch no Python object). Every read and change of
/// engine state goes through it, so a thread that waits for an engine busy on
/// another thread never stops the other Python threads.
template <class F>
auto without_gil_locked(std::mutex& mutex, F&& f) {
  py::gil_scoped_release release;
  std::lock_guard lock(mutex);
  return std::forward<F>(f)();
}

/// The settings an Explorer or Map was built with, Python's FrozenConfig: a
/// Config whose always_update_distance cannot be set, since setting it on this
/// copy would change nothing.
struct FrozenConfig : ExplorerConfig {};

/// A depth camera and the metres per unit of its uint16 images.
struct PyCamera {
  DepthCamera camera;
  double depth_scale = 0.001;
};

/// A map as Python sees it: the grid (an engine's, or owned when it is a
/// finished trial's), the config it was built with, and the ROI as one byte
/// per cell. The grid keeps the ROI as a bit of its flag bytes, which numpy
/// cannot view; roi is that bit, copied in place whenever the ROI changed
/// (sync_roi), so a Python view of it stays current.
class MapData {
 public:
  /// An engine's map: `explorer` and `mutex` outlive this object.
  MapData(const Explorer& explorer, std::mutex& mutex);
  /// A finished map owned here, built with `config` by an engine for
  /// `objective` whose last stats() were `stats`.
  MapData(std::unique_ptr<OccupancyGrid> grid, ExplorerConfig config, const std::string& objective,
          nlohmann::json stats);

  const OccupancyGrid& grid() const { return *grid_; }
  const ExplorerConfig& config() const { return config_; }
  /// Whether the grid's eq. 1 distances were kept up to date: the engine skips
  /// them when its objective does not read them (ExplorerConfig::always_update_distance).
  bool keeps_distance() const { return keeps_distance_; }
  const uint8_t* roi_data() const { return roi_.data(); }
  /// Copies the grid's ROI bit into roi if the engine's ROI changed since the
  /// last copy (its human views, which mark the ROI as they are added, changed
  /// in number). Call with the engine locked; Engine::locked does after every use.
  void sync_roi();
  /// The engine's stats() (stats.json): now, or as the finished engine left them.
  nlohmann::json stats() const;
  /// f() without the GIL, serialised with the engine's changes (without_gil_locked;
  /// an owned map has a lock of its own).
  template <class F>
  auto locked(F&& f) const {
    return without_gil_locked(*mutex_, std::forward<F>(f));
  }

 private:
  std::unique_ptr<OccupancyGrid> owned_;
  const OccupancyGrid* grid_;
  const Explorer* explorer_ = nullptr;
  ExplorerConfig config_;
  bool keeps_distance_ = true;
  std::unique_ptr<std::mutex> own_mutex_;
  std::mutex* mutex_;
  std::vector<uint8_t> roi_;
  size_t roi_views_copied_ = 0;
  nlohmann::json final_stats_;

  void copy_roi();
};

/// Python's Explorer: the engine, its map and the lock that serialises every
/// use of it (explorer.h asks its callers for that).
struct Engine : std::enable_shared_from_this<Engine> {
  Engine(const ExplorerConfig& config, const std::string& objective);
  /// f(explorer) without the GIL and under the engine's lock: the only way the
  /// binding reaches the engine after construction.
  template <class F>
  auto locked(F&& f) {
    return without_gil_locked(mutex, [&] {
      struct SyncRoi {  // also when f throws: a view may have marked the ROI before failing
        MapData& map;
        ~SyncRoi() { map.sync_roi(); }
      } sync{map};
      return f(explorer);
    });
  }
  std::mutex mutex;
  Explorer explorer;
  MapData map;
};

// ---- conversions (convert.cc); `what` names the argument in messages ----

/// Raises MemoryError with `message` (pybind11 has no C++ exception for it).
[[noreturn]] void raise_memory_error(const std::string& message);
/// obj as a numpy array: ValueError "{what}: not an array of numbers (numpy's
/// reason)" when numpy cannot make one (a ragged list, a failing __array__),
/// MemoryError naming `what` when it runs out of memory.
py::array as_array(py::handle obj, const char* what);
/// `a` as a C-contiguous array of T (a copy unless it is one already), numpy's
/// casting rules; its failures raise as as_array's do.
template <class T>
py::array_t<T, py::array::c_style> c_array(const py::array& a, const char* what);
/// A fresh float64 (3,) array of v.
py::array vec3_array(const Eigen::Vector3d& v);

/// A 4x4 world-from-camera array (any real dtype): finite, bottom row
/// [0, 0, 0, 1] and a rotation block (check_rigid_pose).
Eigen::Isometry3d to_pose(py::handle obj, const char* what);
/// A 4x4 float64 array of a pose.
py::array pose_array(const Eigen::Isometry3d& pose);
/// A length-3 vector of finite numbers.
Eigen::Vector3d to_vec3(py::handle obj, const char* what);
/// K 4x4 poses (a (K, 4, 4) array or a sequence of 4x4 arrays), each checked as to_pose.
std::vector<Eigen::Isometry3d> to_poses(py::handle obj, const char* what);

/// An N x 3 float32 or float64 array of points, viewed when it is C-contiguous
/// float32 and rounded to float32 otherwise (the engine's point type). Finiteness
/// is left to the engine, which names the bad point. `array` must outlive the span.
class Points {
 public:
  Points(py::handle obj, const char* what);
  std::span<const Eigen::Vector3f> span() const { return span_; }

 private:
  py::array array_;
  std::vector<Eigen::Vector3f> copy_;
  std::span<const Eigen::Vector3f> span_;
};

/// An H x W depth image of `camera`: uint16 times camera.depth_scale, or float32 metres.
DepthImage to_depth(py::handle obj, const PyCamera& camera, const char* what);
/// A float32 H x W copy of a depth image.
py::array depth_array(const DepthImage& image);

/// A read-only view of `count` cells of T at `data`, shaped (nx, ny, nz) in
/// the grid's storage order (x fastest: Fortran order); `base` keeps the memory alive.
template <class T>
py::array grid_view(const T* data, const Eigen::Vector3i& dims, py::handle base);
/// A fresh (nx, ny, nz) Fortran-ordered array of `values` (one per cell in grid order).
template <class T>
py::array grid_array(const std::vector<T>& values, const Eigen::Vector3i& dims);

/// JSON as Python dicts, lists, numbers, strings, bools and None.
py::object to_python(const nlohmann::json& j);
/// A str or os.PathLike as a filesystem path (TypeError otherwise).
std::string to_path(py::handle obj);
/// An int (or numpy integer, not a bool) in [0, 2^64) as a seed: ValueError
/// "{what}: ..." naming the value otherwise, where pybind11's own conversion
/// gives a many-line TypeError.
uint64_t to_seed(py::handle obj, const char* what);
/// The same for an int of C++'s `int` range (sizes, downsampling): the
/// callee checks what values make sense.
int to_int(py::handle obj, const char* what);

/// The engine config `coexplore map` and `coexplore replay` take, at a str or os.PathLike path.
ExplorerConfig load_config(py::object path);

// ---- one per file ----
void bind_config(py::module_& m);
void bind_map(py::module_& m);
void bind_engine(py::module_& m);
void bind_objective(py::module_& m);
void bind_sim(py::module_& m);

}  // namespace coexplore::python
