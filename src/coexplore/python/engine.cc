// coexplore.Explorer (the engine), its Plan and Candidate answers,
// coexplore.RobotState and camera_pose_from_yaw.
#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <stdexcept>

#include "coexplore/io/map_writers.h"
#include "coexplore/python/bindings.h"
#include "coexplore/sensor/frames.h"

namespace coexplore::python {

Engine::Engine(const ExplorerConfig& config, const std::string& objective)
    : explorer(config, objective), map(explorer, mutex) {}

namespace {

PointFrame to_frame(const std::string& frame) {
  if (frame == "camera") return PointFrame::kCamera;
  if (frame == "world") return PointFrame::kWorld;
  throw std::invalid_argument(fmt::format("frame must be 'camera' or 'world', got '{}'", frame));
}

py::dict report_dict(const FrameReport& r) {
  py::dict d;
  d["points"] = r.points;
  d["roi_marked"] = r.roi_marked;
  d["scan"] = to_python(scan_report_json(r.scan));
  return d;
}

// One frame for the engine: the arguments checked and converted with the GIL
// held, fused without it (under the engine's lock).
py::dict add_frame(Engine& e, bool human, double t, py::object pose_obj, py::object points, py::object depth,
                   std::optional<PyCamera> camera, const std::string& frame) {
  const char* call = human ? "add_human_view" : "add_robot_frame";
  const std::string pose_name = fmt::format("{}: pose", call);
  const Eigen::Isometry3d pose = to_pose(pose_obj, pose_name.c_str());
  const bool has_points = !points.is_none(), has_depth = !depth.is_none();
  if (has_points == has_depth) throw std::invalid_argument(fmt::format("{}: give points or depth (exactly one)", call));
  FrameReport r;
  if (has_points) {
    if (camera) throw std::invalid_argument(fmt::format("{}: a camera goes with depth, not with points", call));
    const std::string name = fmt::format("{}: points", call);
    const Points p(points, name.c_str());
    const PointFrame f = to_frame(frame);
    r = e.locked([&](Explorer& x) {
      return human ? x.add_human_view(t, pose, p.span(), f) : x.add_robot_frame(t, pose, p.span(), f);
    });
  } else {
    if (!camera) throw std::invalid_argument(fmt::format("{}: depth needs its camera", call));
    if (frame != "camera") throw std::invalid_argument(fmt::format("{}: a depth image is in the camera frame", call));
    const std::string name = fmt::format("{}: depth", call);
    const DepthImage image = to_depth(depth, *camera, name.c_str());
    r = e.locked([&](Explorer& x) {
      return human ? x.add_human_view(t, pose, image, camera->camera) : x.add_robot_frame(t, pose, image, camera->camera);
    });
  }
  return report_dict(r);
}

// The state plan(t, position, yaw, velocity) describes: the unicycle model
// keeps the velocity's component along the heading and its vertical one.
RobotState state_from(py::object position, double yaw, py::object velocity) {
  if (!std::isfinite(yaw)) throw std::invalid_argument(fmt::format("plan: yaw is not finite ({})", yaw));
  RobotState s = RobotState::At(to_vec3(position, "plan: position"), yaw);
  if (!velocity.is_none()) {
    const Eigen::Vector3d v = to_vec3(velocity, "plan: velocity");
    s.v_x = v.x() * std::cos(yaw) + v.y() * std::sin(yaw);
    s.v_z = v.z();
  }
  return s;
}

Plan plan_with(Engine& e, double t, const RobotState& state) {
  return e.locked([&](Explorer& x) { return x.plan(t, state); });
}

py::array trajectory_array(const Plan& p) {
  py::array_t<double> a({py::ssize_t(p.trajectory.size()), py::ssize_t(4)});
  auto w = a.mutable_unchecked<2>();
  for (size_t i = 0; i < p.trajectory.size(); ++i) {
    const TrajectorySample& s = p.trajectory[i];
    w(i, 0) = s.position.x();
    w(i, 1) = s.position.y();
    w(i, 2) = s.position.z();
    w(i, 3) = s.yaw;
  }
  return a;
}

void bind_state(py::module_& m) {
  py::class_<RobotState>(m, "RobotState",
                         "The robot's reference state: world position (m), yaw about world z (rad), body forward "
                         "speed v_x, vertical speed v_z, yaw rate, and their time derivatives a_x, a_z, yaw_accel.")
      .def(py::init([](py::object position, double yaw, double v_x, double v_z, double yaw_rate, double a_x, double a_z,
                       double yaw_accel) {
             RobotState s = RobotState::At(to_vec3(position, "RobotState: position"), yaw);
             s.v_x = v_x;
             s.v_z = v_z;
             s.yaw_rate = yaw_rate;
             s.a_x = a_x;
             s.a_z = a_z;
             s.yaw_accel = yaw_accel;
             return s;
           }),
           py::arg("position"), py::arg("yaw"), py::arg("v_x") = 0.0, py::arg("v_z") = 0.0, py::arg("yaw_rate") = 0.0,
           py::arg("a_x") = 0.0, py::arg("a_z") = 0.0, py::arg("yaw_accel") = 0.0,
           "A state at `position` heading `yaw`, at rest unless the rates are given.")
      .def_property_readonly("position", [](const RobotState& s) { return vec3_array(s.position); },
                             "World position (m), a fresh float64 array.")
      .def_readonly("yaw", &RobotState::yaw, "Heading about world z (rad).")
      .def_readonly("v_x", &RobotState::v_x, "Body forward speed (m/s).")
      .def_readonly("v_z", &RobotState::v_z, "Vertical speed (m/s).")
      .def_readonly("yaw_rate", &RobotState::yaw_rate, "Yaw rate (rad/s).")
      .def_readonly("a_x", &RobotState::a_x, "d(v_x)/dt (m/s^2).")
      .def_readonly("a_z", &RobotState::a_z, "d(v_z)/dt (m/s^2).")
      .def_readonly("yaw_accel", &RobotState::yaw_accel, "d(yaw_rate)/dt (rad/s^2).")
      .def("__repr__", [](const RobotState& s) {
        return fmt::format("RobotState(position=({:.4f}, {:.4f}, {:.4f}), yaw={:.4f}, v_x={:.4f}, v_z={:.4f}, yaw_rate={:.4f})",
                           s.position.x(), s.position.y(), s.position.z(), s.yaw, s.v_x, s.v_z, s.yaw_rate);
      });

  m.def(
      "camera_pose_from_yaw",
      [](py::object position, double yaw) {
        if (!std::isfinite(yaw)) throw std::invalid_argument("camera_pose_from_yaw: yaw is not finite");
        return pose_array(camera_pose_from_yaw(to_vec3(position, "camera_pose_from_yaw: position"), yaw));
      },
      py::arg("position"), py::arg("yaw"),
      "The 4x4 world-from-camera pose of the robot's forward camera (optical z along the heading, level) at "
      "`position` with heading `yaw`: the pose the simulator renders the robot's frames from.");
}

void bind_plan(py::module_& m) {
  py::class_<CandidateEvaluation>(m, "Candidate", "One candidate motion of a plan: its collision check and its score.")
      .def_property_readonly("feasible", &CandidateEvaluation::feasible, "Whether the motion passed the collision check.")
      .def_readonly("score", &CandidateEvaluation::score, "The objective at its end viewpoint; NaN when not scored.")
      .def_property_readonly("kind", [](const CandidateEvaluation& c) { return to_string(c.primitive.kind()); },
                             "'forward', 'turn_in_place' or 'hover'.")
      .def_property_readonly("reason", [](const CandidateEvaluation& c) { return to_string(c.collision.reason); },
                             "Why the check failed, or 'none'.")
      .def_property_readonly("end_pose", [](const CandidateEvaluation& c) { return pose_array(c.primitive.end_viewpoint()); },
                             "The 4x4 world-from-camera pose at the motion's end, where it was scored.");

  py::class_<Plan>(m, "Plan", "The answer of Explorer.plan: the chosen motion, why, and every candidate.")
      .def_readonly("t", &Plan::t, "The plan's time stamp (s): the chosen motion starts here.")
      .def_readonly("chosen", &Plan::library_index,
                    "Index of the chosen motion in the planner's forward library, -1 for a fallback (turn, hover).")
      .def_property_readonly("outcome", [](const Plan& p) { return to_string(p.outcome()); },
                             "'best', 'uninformative', 'fallback_turn', 'fallback_hover' or 'no_safe_motion'.")
      .def_property_readonly("score", &Plan::score, "The chosen motion's score (NaN for an unscored fallback).")
      .def_property_readonly("trajectory", &trajectory_array,
                             "K x 4 float64 (x, y, z, yaw) of the chosen motion at the mapping period from t, and at "
                             "its end.")
      .def_property_readonly("times", [](const Plan& p) {
            py::array_t<double> a(static_cast<py::ssize_t>(p.trajectory.size()));
            for (size_t i = 0; i < p.trajectory.size(); ++i) a.mutable_at(i) = p.trajectory[i].t;
            return a;
          }, "The K absolute times (s) of the trajectory's rows.")
      .def_property_readonly("candidates", [](const Plan& p) {
            py::list l;
            for (const CandidateEvaluation& c : p.result.candidates) l.append(py::cast(c));
            return l;
          }, "Every candidate: the forward library in order, then the two turns in place, then hover.")
      .def_property_readonly("plan_ms", &Plan::planning_ms, "Wall time of the planning step (ms).");
}

}  // namespace

void bind_engine(py::module_& m) {
  bind_state(m);
  bind_plan(m);
  py::class_<Engine, std::shared_ptr<Engine>>(
      m, "Explorer",
      "The exploration engine: the shared map, the ROI, the objective and the planner. Feed it the human's "
      "views and the robot's frames (poses are 4x4 world-from-camera arrays, camera z forward, x right, y "
      "down; each stream's times must not go back) and ask it for the next motion. Calls that change it "
      "release the GIL and are serialised by a lock.")
      .def(py::init([](py::object config, const std::string& objective) {
             const ExplorerConfig c =
                 py::isinstance<ExplorerConfig>(config) ? config.cast<ExplorerConfig>() : load_config(config);
             // Filling a large grid takes seconds: other Python threads run meanwhile.
             py::gil_scoped_release release;
             return std::make_shared<Engine>(c, objective);
           }),
           py::arg("config"), py::arg("objective") = "oavi",
           "An engine for `objective` ('csqmi', 'roi_csqmi' or 'oavi') from a Config or a config path; "
           "ValueError for an invalid config or an unknown objective.")
      .def(
          "add_human_view",
          [](Engine& e, double t, py::object pose, py::object points, py::object depth, std::optional<PyCamera> camera,
             const std::string& frame) { return add_frame(e, true, t, pose, points, depth, camera, frame); },
          py::arg("t"), py::arg("pose"), py::arg("points") = py::none(), py::arg("depth") = py::none(),
          py::arg("camera") = py::none(), py::arg("frame") = "camera",
          "A human view at time t (s): marks the ROI (the central fov_fraction of the view's frustum) and fuses "
          "the scan. Give points, an N x 3 float32/float64 array in `frame` ('camera' or 'world'), or depth, an "
          "H x W uint16 (times camera.depth_scale) or float32 (metres; 0 or NaN: no return) image with its camera (max range = the "
          "configured human sensor's). Returns a dict of what was fused.")
      .def(
          "add_robot_frame",
          [](Engine& e, double t, py::object pose, py::object points, py::object depth, std::optional<PyCamera> camera,
             const std::string& frame) { return add_frame(e, false, t, pose, points, depth, camera, frame); },
          py::arg("t"), py::arg("pose"), py::arg("points") = py::none(), py::arg("depth") = py::none(),
          py::arg("camera") = py::none(), py::arg("frame") = "camera",
          "A robot depth frame at time t (s), fused into the map; the arguments as add_human_view (a depth "
          "camera's max range must be the configured robot sensor's). RuntimeError before the first human view.")
      .def(
          "plan",
          [](Engine& e, double t, py::object position, double yaw, py::object velocity) {
            return plan_with(e, t, state_from(position, yaw, velocity));
          },
          py::arg("t"), py::arg("position"), py::arg("yaw"), py::arg("velocity") = py::none(),
          "Chooses and commits to the next motion from `position` (m) heading `yaw` (rad) at time t, with the "
          "world velocity (m/s; its component along the heading and its vertical one are used) or at rest.")
      .def(
          "plan", [](Engine& e, double t, const RobotState& state) { return plan_with(e, t, state); }, py::arg("t"),
          py::arg("state"),
          "The same from a full RobotState, e.g. reference_state(t) while flying a plan (it carries the "
          "accelerations the next motion starts from).")
      .def(
          "reference_state",
          [](Engine& e, double t) { return e.locked([&](const Explorer& x) { return x.reference_state(t); }); },
          py::arg("t"),
          "The committed motion's reference state at time t (its end pose at rest after its duration); "
          "RuntimeError before the first plan.")
      .def(
          "save",
          [](Engine& e, py::object dir) {
            const std::string path = to_path(dir);
            e.locked([&](const Explorer& x) { x.save(path); });
          },
          py::arg("dir"), "Writes dir/map.bt, cells.ply and stats.json (stats()) together, all or none: the files `coexplore map` writes.")
      .def_property_readonly(
          "map", [](Engine& e) { return std::shared_ptr<MapData>(e.shared_from_this(), &e.map); },
          "The shared map (always the same object; it and its views keep the engine alive).")
      .def("stats", [](py::object self) { return self.attr("map").attr("stats")(); }, "Map.stats() of the engine's map.")
      .def_property_readonly("config",
                             [](Engine& e) { return e.locked([](const Explorer& x) { return FrozenConfig{x.config()}; }); },
                             "The Config the engine was built with, as a read-only FrozenConfig.")
      .def_property_readonly(
          "objective", [](Engine& e) { return e.locked([](const Explorer& x) { return std::string(x.objective().name()); }); },
          "The objective's name.")
      .def(
          "roi_contains",
          [](Engine& e, py::object p) {
            const Eigen::Vector3d point = to_vec3(p, "roi_contains: point");
            return e.locked([&](const Explorer& x) { return x.roi_contains(point); });
          },
          py::arg("point"), "Whether a world point lies in the union of the human views' frusta.");
}

}  // namespace coexplore::python
