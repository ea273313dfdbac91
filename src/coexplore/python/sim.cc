// The simulator: coexplore.World (ground truth, rendered depth), load_world,
// TrialConfig / load_trial_config, trial_seed and run_trial.
#include <fmt/format.h>

#include <optional>
#include <stdexcept>

#include "coexplore/experiments/study_config.h"
#include "coexplore/experiments/trial.h"
#include "coexplore/python/bindings.h"
#include "coexplore/sim/ray_scene.h"
#include "coexplore/sim/simulated_camera.h"
#include "coexplore/sim/world.h"

namespace coexplore::python {
namespace {

/// A world and its ray-casting scene (built once, read from any thread).
struct PyWorld {
  explicit PyWorld(World w) : world(std::move(w)), scene(world.mesh) {}
  World world;
  RayScene scene;
};

std::shared_ptr<PyWorld> load_py_world(py::object name_or_yaml) {
  const std::string name = to_path(name_or_yaml);
  py::gil_scoped_release release;
  return std::make_shared<PyWorld>(load_world(name));
}

SimulatedCamera sim_camera(const PyCamera& camera, double noise_stddev, int extra_downsample) {
  SimCameraOptions o;
  o.noise_stddev = noise_stddev;
  o.extra_downsample = extra_downsample;
  return SimulatedCamera(camera.camera, o);
}

struct TrialResult {
  py::dict series, summary;
  py::array trajectory;
  std::shared_ptr<MapData> map;
};

TrialResult simulate_py_trial(py::object env, const std::string& objective, uint64_t seed,
                              std::optional<double> duration, py::object config) {
  TrialConfig tc = config.is_none() ? default_study_config().trial
                   : py::isinstance<TrialConfig>(config) ? config.cast<TrialConfig>()
                                                          : load_study_config(to_path(config)).trial;
  if (duration) tc.duration_s = *duration;
  check_objective_name(objective);
  std::optional<TrialOutcome> o;
  std::optional<World> loaded;
  const World* world = py::isinstance<PyWorld>(env) ? &env.cast<const PyWorld&>().world : nullptr;
  const std::string name = world ? std::string() : to_path(env);
  {
    py::gil_scoped_release release;  // a named world loads without the GIL too (a cave: most of a second)
    if (!world) world = &loaded.emplace(load_world(name));
    o.emplace(run_trial(*world, objective, seed, tc));
  }
  TrialResult r;
  const std::vector<TimeSeriesRow>& rows = o->series;
  auto column = [&](double TimeSeriesRow::*field) {
    py::array_t<double> a(static_cast<py::ssize_t>(rows.size()));
    for (size_t i = 0; i < rows.size(); ++i) a.mutable_at(i) = rows[i].*field;
    return a;
  };
  const std::pair<const char*, double TimeSeriesRow::*> columns[] = {
      {"t", &TimeSeriesRow::t}, {"roi_entropy", &TimeSeriesRow::roi_entropy}, {"map_entropy", &TimeSeriesRow::map_entropy},
      {"x", &TimeSeriesRow::x}, {"y", &TimeSeriesRow::y},                     {"z", &TimeSeriesRow::z},
      {"yaw", &TimeSeriesRow::yaw}, {"plan_ms", &TimeSeriesRow::plan_ms}};
  for (const auto& [name, field] : columns) r.series[name] = column(field);
  r.summary = to_python(to_json(o->summary));
  py::array_t<float> traj({py::ssize_t(o->trajectory.size()), py::ssize_t(3)});
  for (size_t i = 0; i < o->trajectory.size(); ++i)
    for (int k = 0; k < 3; ++k) traj.mutable_data()[3 * i + k] = o->trajectory[i][k];
  r.trajectory = traj;
  r.map = std::make_shared<MapData>(std::move(o->map), tc.explorer_config(*world), objective, std::move(o->stats));
  return r;
}

void bind_trial_config(py::module_& m) {
  py::class_<TrialConfig>(m, "TrialConfig",
                          "How a simulated trial runs (the trial, robot, human, objective and planning sections of "
                          "a study config).")
      .def_readonly("duration_s", &TrialConfig::duration_s, "Simulated seconds.")
      .def_readonly("resolution", &TrialConfig::resolution, "Grid resolution (m); 0 = the world's own.")
      .def_readonly("start_clearance", &TrialConfig::start_clearance,
                    "Clearance (m) beyond the robot radius required at the start.")
      .def_property_readonly("robot_extra_downsample", [](const TrialConfig& c) { return c.robot_sim.extra_downsample; },
                             "Extra subsampling of the robot camera's rays (every e-th used column and row).")
      .def_property_readonly("robot_noise_stddev", [](const TrialConfig& c) { return c.robot_sim.noise_stddev; },
                             "Gaussian z-depth noise of the robot's frames (m).")
      .def_property_readonly("human_noise_stddev", [](const TrialConfig& c) { return c.human_sim.noise_stddev; },
                             "Gaussian z-depth noise of the human's view (m).")
      .def("explorer_config", [](const TrialConfig& c, const PyWorld& w) { return c.explorer_config(w.world); },
           py::arg("world"), "The engine's Config of a trial in `world` (its box, and its resolution unless set).")
      .def(
          "robot_start",
          [](const TrialConfig& c, const PyWorld& w, py::object seed_obj) {
            const uint64_t seed = to_seed(seed_obj, "robot_start: seed");
            const double radius = c.planner.collision.robot_radius + c.start_clearance;
            Eigen::Vector3d start;
            {
              py::gil_scoped_release release;
              start = sample_robot_start(w.world, w.scene, radius, trial_stream_seed(seed, 1));
            }
            return vec3_array(start);
          },
          py::arg("world"), py::arg("seed"), "The robot's start position (m) in a trial of `world` with `seed`.");
  m.def(
      "load_trial_config",
      [](std::optional<py::object> path) {
        return path ? load_study_config(to_path(*path)).trial : default_study_config().trial;
      },
      py::arg("path") = py::none(),
      "The trial settings of a study config YAML (as `coexplore trial --config` reads it), or the defaults.");
  m.def(
      "trial_seed",
      [](py::object seed, py::object stream) {
        return trial_stream_seed(to_seed(seed, "trial_seed: seed"), to_seed(stream, "trial_seed: stream"));
      },
      py::arg("seed"), py::arg("stream"),
      "The seed of one of a trial's random streams: 1 the robot's start, 2 the human view's noise, 1000 + k "
      "the noise of robot frame k.");
}

}  // namespace

void bind_sim(py::module_& m) {
  py::class_<PyWorld, std::shared_ptr<PyWorld>>(m, "World",
                                                "A ground-truth world: a triangle mesh, the map box and the human's pose.")
      .def_property_readonly("name", [](const PyWorld& w) { return w.world.name; }, "The world's name.")
      .def_property_readonly("description", [](const PyWorld& w) { return w.world.description; }, "What it is.")
      .def_property_readonly("box_min", [](const PyWorld& w) { return vec3_array(w.world.box.min()); }, "Map box lower corner (m).")
      .def_property_readonly("box_max", [](const PyWorld& w) { return vec3_array(w.world.box.max()); }, "Map box upper corner (m).")
      .def_property_readonly("resolution", [](const PyWorld& w) { return w.world.resolution; }, "Suggested cell edge (m).")
      .def_property_readonly("human_pose", [](const PyWorld& w) { return pose_array(w.world.human_pose); },
                             "The human's head camera, 4x4 world-from-camera.")
      .def_property_readonly("human_yaw", [](const PyWorld& w) { return w.world.human_yaw(); },
                             "Heading of the human's optical axis about world z (rad).")
      .def(
          "render_depth",
          [](const PyWorld& w, py::object pose_obj, const PyCamera& camera, double noise_stddev, py::object seed_obj) {
            const Eigen::Isometry3d pose = to_pose(pose_obj, "render_depth: pose");
            const uint64_t seed = to_seed(seed_obj, "render_depth: seed");
            const SimulatedCamera cam = sim_camera(camera, noise_stddev, 1);
            std::optional<DepthImage> image;
            {
              py::gil_scoped_release release;
              image.emplace(cam.render_depth(w.scene, pose, seed));
            }
            return depth_array(*image);
          },
          py::arg("pose"), py::arg("camera"), py::arg("noise_stddev") = 0.0, py::arg("seed") = 0,
          "The H x W float32 z-depth image (m) the camera sees from `pose` (4x4 world-from-camera) at the pixels "
          "it uses (every downsample-th of each row and column, the ones the engine reads); 0 = no return within "
          "max range, and at the other pixels. `seed` drives the optional Gaussian noise.")
      .def(
          "capture",
          [](const PyWorld& w, py::object pose_obj, const PyCamera& camera, double noise_stddev, py::object seed_obj,
             py::object extra_obj) {
            const Eigen::Isometry3d pose = to_pose(pose_obj, "capture: pose");
            const uint64_t seed = to_seed(seed_obj, "capture: seed");
            const int extra = to_int(extra_obj, "capture: extra_downsample");
            const SimulatedCamera cam = sim_camera(camera, noise_stddev, extra);
            std::vector<Eigen::Vector3f> points;
            {
              py::gil_scoped_release release;
              cam.capture(w.scene, pose, seed, points);
            }
            py::array_t<float> a({py::ssize_t(points.size()), py::ssize_t(3)});
            for (size_t i = 0; i < points.size(); ++i)
              for (int k = 0; k < 3; ++k) a.mutable_data()[3 * i + k] = points[i][k];
            return a;
          },
          py::arg("pose"), py::arg("camera"), py::arg("noise_stddev") = 0.0, py::arg("seed") = 0,
          py::arg("extra_downsample") = 1,
          "The N x 3 float32 world-frame points the simulated camera returns (what a trial fuses, with "
          "frame='world'): real returns, and a point just beyond max range along each no-return ray.")
      .def(
          "sphere_contact",
          [](const PyWorld& w, py::object p, double radius) { return w.scene.sphere_contact(to_vec3(p, "sphere_contact: point"), radius); },
          py::arg("point"), py::arg("radius"), "Whether a sphere of `radius` (m) at `point` touches the mesh.")
      .def("__repr__", [](const PyWorld& w) { return fmt::format("World('{}')", w.world.name); });

  m.def("load_world", &load_py_world, py::arg("name_or_yaml"),
        "A built-in world (single_wall, two_walls, multiple_obstacles; room_small_single_wall, "
        "room_small_two_walls, room_small_multiple_obstacles: the same obstacles in a 16 x 20 x 5 m room; cave, "
        "cave:SEED, arena) or a world YAML "
        "file; ValueError for an unknown name.");

  bind_trial_config(m);

  py::class_<TrialResult>(m, "TrialResult", "A finished simulated trial.")
      .def_readonly("series", &TrialResult::series,
                    "The per-second time series (timeseries.csv) as float64 arrays: t, roi_entropy, map_entropy, x, "
                    "y, z, yaw, plan_ms.")
      .def_readonly("summary", &TrialResult::summary, "summary.json as a dict.")
      .def_readonly("trajectory", &TrialResult::trajectory,
                    "N x 3 float32 robot positions at every mapping step (trajectory.ply).")
      .def_readonly("map", &TrialResult::map, "The final map.");

  m.def(
      "run_trial",
      [](py::object env, const std::string& objective, py::object seed, std::optional<double> duration,
         py::object config) {
        TrialResult r = simulate_py_trial(env, objective, to_seed(seed, "run_trial: seed"), duration, config);
        return py::make_tuple(r.series, r.summary);
      },
      py::arg("env"), py::arg("objective"), py::arg("seed"), py::arg("duration") = py::none(),
      py::arg("config") = py::none(),
      "Runs one simulated trial as `coexplore trial` does: env a World or a world name / YAML, objective "
      "'csqmi', 'roi_csqmi' or 'oavi', duration in simulated seconds (None: the config's), config None (the "
      "defaults), a study config path or a TrialConfig. Returns (series, summary): the per-second time series "
      "(timeseries.csv) as a dict of float64 arrays t, roi_entropy, map_entropy, x, y, z, yaw, plan_ms, and "
      "summary.json as a dict. simulate_trial gives the trajectory and the final map too. Like `coexplore "
      "trial` it runs to the end: Ctrl-C is seen once it returns (other Python threads run meanwhile).");
  m.def(
      "simulate_trial",
      [](py::object env, const std::string& objective, py::object seed, std::optional<double> duration,
         py::object config) {
        return simulate_py_trial(env, objective, to_seed(seed, "simulate_trial: seed"), duration, config);
      },
      py::arg("env"), py::arg("objective"), py::arg("seed"),
      py::arg("duration") = py::none(), py::arg("config") = py::none(),
      "run_trial's trial, with everything it leaves: a TrialResult with the series and summary of run_trial, "
      "the robot's position at every mapping step and the final map.");
}

}  // namespace coexplore::python
