// coexplore.Config (the engine's settings), coexplore.load_config and
// coexplore.Camera (a depth camera with the scale of its uint16 images).
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "coexplore/python/bindings.h"

namespace coexplore::python {
ExplorerConfig load_config(py::object path) { return load_explorer_config(to_path(path)); }

namespace {

// A camera from make() and its uint16 scale, its errors prefixed with `what`
// (the Python name that built it).
template <class Make>
PyCamera make_camera(const char* what, Make&& make, double depth_scale) {
  try {
    check_depth_scale(depth_scale);
    return PyCamera{make(), depth_scale};
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", what, e.what()));
  }
}

}  // namespace

void bind_config(py::module_& m) {
  py::class_<PyCamera>(m, "Camera",
                       "A pinhole depth camera (optical frame: z forward, x right, y down): intrinsics in pixels, "
                       "range limits in metres, the downsampling k (every k-th pixel is used) and depth_scale, "
                       "the metres per unit of its uint16 depth images.")
      .def(py::init([](py::object width, py::object height, double fx, double fy, double cx, double cy,
                       double min_range, double max_range, py::object downsample, double depth_scale) {
             const int w = to_int(width, "Camera: width"), h = to_int(height, "Camera: height");
             const int ds = to_int(downsample, "Camera: downsample");
             return make_camera("Camera", [&] {
               return DepthCamera({w, h, fx, fy, cx, cy}, min_range, max_range, ds);
             }, depth_scale);
           }),
           py::arg("width"), py::arg("height"), py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"),
           py::arg("min_range") = 0.1, py::arg("max_range") = 5.0, py::arg("downsample") = 1,
           py::arg("depth_scale") = 0.001,
           "Builds a camera; ValueError for non-positive sizes, focal lengths, ranges (0 <= min < max) or "
           "downsampling.")
      .def_static(
          "d455",
          [](double max_range, py::object downsample, double min_range, double depth_scale) {
            const int ds = to_int(downsample, "Camera.d455: downsample");
            return make_camera("Camera.d455", [&] { return DepthCamera::D455(max_range, ds, min_range); },
                               depth_scale);
          },
          py::arg("max_range"), py::arg("downsample"), py::arg("min_range") = 0.1, py::arg("depth_scale") = 0.001,
          "The Intel RealSense D455 depth stream (848 x 480, 87 x 58 degrees) with this range and downsampling.")
      .def_property_readonly("width", [](const PyCamera& c) { return c.camera.intrinsics().width; }, "Image width (px).")
      .def_property_readonly("height", [](const PyCamera& c) { return c.camera.intrinsics().height; }, "Image height (px).")
      .def_property_readonly("fx", [](const PyCamera& c) { return c.camera.intrinsics().fx; }, "Focal length x (px).")
      .def_property_readonly("fy", [](const PyCamera& c) { return c.camera.intrinsics().fy; }, "Focal length y (px).")
      .def_property_readonly("cx", [](const PyCamera& c) { return c.camera.intrinsics().cx; }, "Principal point x (px).")
      .def_property_readonly("cy", [](const PyCamera& c) { return c.camera.intrinsics().cy; }, "Principal point y (px).")
      .def_property_readonly("min_range", [](const PyCamera& c) { return c.camera.min_range(); }, "Closest return (m).")
      .def_property_readonly("max_range", [](const PyCamera& c) { return c.camera.max_range(); }, "Farthest return (m).")
      .def_property_readonly("downsample", [](const PyCamera& c) { return c.camera.downsample(); },
                             "Every k-th pixel of each row and column is used.")
      .def_property_readonly("depth_scale", [](const PyCamera& c) { return c.depth_scale; },
                             "Metres per unit of a uint16 depth image.")
      .def("__repr__", [](const PyCamera& c) {
        const Intrinsics& k = c.camera.intrinsics();
        return fmt::format("Camera({}x{}, fx={:.6g}, fy={:.6g}, range=[{}, {}] m, downsample={}, depth_scale={})", k.width,
                           k.height, k.fx, k.fy, c.camera.min_range(), c.camera.max_range(), c.camera.downsample(),
                           c.depth_scale);
      });

  py::class_<ExplorerConfig>(m, "Config",
                             "The engine's settings: the grid, the human and robot sensors, the objective and "
                             "the planner (load_config reads them from YAML).")
      .def_property_readonly("resolution", [](const ExplorerConfig& c) { return c.map.grid.resolution; },
                             "Grid cell edge (m).")
      .def_property_readonly("grid_min", [](const ExplorerConfig& c) { return vec3_array(c.map.grid.min); },
                             "The grid box's lower corner (m).")
      .def_property_readonly("grid_max", [](const ExplorerConfig& c) { return vec3_array(c.map.grid.geometry().max()); },
                             "The grid box's upper corner, rounded up to whole cells (m).")
      .def_property_readonly("robot_camera", [](const ExplorerConfig& c) { return PyCamera{c.map.robot.camera}; },
                             "The robot's depth camera (depth_scale 0.001).")
      .def_property_readonly("human_camera", [](const ExplorerConfig& c) { return PyCamera{c.map.human.camera}; },
                             "The human's depth camera (depth_scale 0.001).")
      .def_property_readonly("mapping_rate_hz", [](const ExplorerConfig& c) { return c.planner.mapping_rate_hz; },
                             "Robot depth frames per second the planner's trajectory is sampled at.")
      .def_property_readonly("planning_rate_hz", [](const ExplorerConfig& c) { return c.planner.planning_rate_hz; },
                             "Plans per second.")
      .def_readwrite("always_update_distance", &ExplorerConfig::always_update_distance,
                     "Keep eq. 1's distances even when the engine's objective does not read them (so Map.distance "
                     "and score_viewpoints(..., 'oavi') work on a CSQMI engine's map); off by default.")
      .def_property_readonly("robot_radius", [](const ExplorerConfig& c) { return c.planner.collision.robot_radius; },
                             "Radius of the sphere the collision check keeps clear (m).")
      .def("__repr__", [](const ExplorerConfig& c) {
        const GridGeometry g = c.map.grid.geometry();
        return fmt::format("Config(grid {}x{}x{} cells of {} m, robot range {} m, human range {} m)", g.dims().x(),
                           g.dims().y(), g.dims().z(), g.resolution(), c.map.robot.camera.max_range(),
                           c.map.human.camera.max_range());
      });

  py::class_<FrozenConfig, ExplorerConfig>(
      m, "FrozenConfig",
      "The Config an Explorer or a Map was built with (Explorer.config, Map.config): a copy, so its "
      "always_update_distance is read-only; set it on a Config before building the Explorer. An Explorer "
      "can be built from it.")
      .def_property_readonly("always_update_distance", [](const FrozenConfig& c) { return c.always_update_distance; },
                             "Whether the engine keeps eq. 1's distances even when its objective does not read them.")
      .def("__setattr__", [](const FrozenConfig&, const std::string& name, py::object) {
        // Python's own message for a read-only property does not name it.
        throw py::attribute_error(fmt::format("FrozenConfig.{} is read-only: a copy of the settings an engine was "
                                              "built with, whose change would change nothing (set always_update_distance "
                                              "on a Config before building the Explorer)",
                                              name));
      });

  m.def("load_config", &load_config, py::arg("path"),
        "Reads an engine config, the file `coexplore map` and `coexplore replay` take: grid (required), human, "
        "robot, objective and planning (the replay section, and sim and study, are accepted unread). Errors are "
        "ValueError with the commands' one-line FILE:LINE: section.key: problem message.");
}

}  // namespace coexplore::python
