#include "coexplore/sim/world.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <vector>

#include "coexplore/base/config_file.h"
#include "coexplore/map/grid_geometry.h"
#include "coexplore/sensor/frames.h"
#include "coexplore/sim/mesh_io.h"
#include "coexplore/sim/ray_scene.h"

namespace coexplore {

namespace {

std::string fmt_vec(const Eigen::Vector3d& v) { return fmt::format("({:g}, {:g}, {:g})", v.x(), v.y(), v.z()); }

}  // namespace

double World::human_yaw() const {
  return camera_yaw(human_pose);
}

void World::validate() const {
  if (mesh.empty()) throw std::invalid_argument(fmt::format("world '{}' has an empty mesh", name));
  mesh.validate();
  if (box.isEmpty() || !((box.max() - box.min()).array() > 0).all()) {
    throw std::invalid_argument(fmt::format("world '{}' has an empty map box {} - {}", name, fmt_vec(box.min()),
                                            fmt_vec(box.max())));
  }
  if (!(resolution > 0 && std::isfinite(resolution))) {
    throw std::invalid_argument(fmt::format("world '{}': resolution must be positive, got {}", name, resolution));
  }
  const Eigen::Vector3d h = human_position();
  if (!h.allFinite() || !box.contains(h)) {
    throw std::invalid_argument(fmt::format("world '{}': human position {} lies outside the map box {} - {}", name,
                                            fmt_vec(h), fmt_vec(box.min()), fmt_vec(box.max())));
  }
  if (!(human_range > 0) || !(human_fov_fraction > 0 && human_fov_fraction <= 1)) {
    throw std::invalid_argument(fmt::format("world '{}': human range {} / FoV fraction {} out of range", name,
                                            human_range, human_fov_fraction));
  }
}

Eigen::AlignedBox3d robot_start_box_around(const Eigen::Vector3d& human, const Eigen::AlignedBox3d& box) {
  const Eigen::Vector3d margin(0.5, 0.5, 0.0);
  Eigen::AlignedBox3d around(human - Eigen::Vector3d(2, 2, 0), human + Eigen::Vector3d(2, 2, 0));
  const Eigen::AlignedBox3d inner(box.min() + margin, box.max() - margin);
  Eigen::AlignedBox3d clipped = around.intersection(inner);
  if (clipped.isEmpty()) clipped = Eigen::AlignedBox3d(human, human);  // degenerate boxes: start at the human
  clipped.min().z() = clipped.max().z() = human.z();
  return clipped;
}

Eigen::Vector3d sample_robot_start(const World& world, const RayScene& scene, double radius, uint64_t seed,
                                   int max_tries) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d lo = world.robot_start_box.min(), size = world.robot_start_box.sizes();
  const Eigen::Vector3d human = world.human_position();
  for (int i = 0; i < max_tries; ++i) {
    const double ux = u(rng), uy = u(rng);  // drawn in a fixed order: x, then y
    const Eigen::Vector3d p = lo + Eigen::Vector3d(ux * size.x(), uy * size.y(), 0.0);
    if (scene.sphere_contact(p, radius)) continue;
    const Eigen::Vector3d d = p - human;
    const double dist = d.norm();
    if (dist > 1e-9 &&
        scene.cast(human.cast<float>(), (d / dist).cast<float>(), 0.0f, static_cast<float>(dist)) <
            std::numeric_limits<float>::infinity()) {
      continue;  // hidden from the human: possibly inside an obstacle
    }
    return p;
  }
  throw std::runtime_error(fmt::format("world '{}': no collision-free robot start for radius {} in {} draws",
                                       world.name, radius, max_tries));
}

World load_world_yaml(const std::string& path) { return parse_world_config(ConfigFile(path)); }

World parse_world_config(const ConfigFile& file) {
  namespace fs = std::filesystem;
  const ConfigSection root = file.top_level();
  root.check_keys({"name", "description", "mesh", "mesh_scale", "box", "resolution", "human", "human_range",
                   "human_fov_fraction"});
  World w;
  w.name = world_name_of(file);
  w.description = root.get("description", w.description);
  const double scale = root.positive("mesh_scale", 1.0);
  const fs::path mesh_path = file.folder() / root.required<std::string>("mesh");

  const ConfigSection box = root.child("box");
  box.check_keys({"min", "max"});
  const Eigen::Vector3d lo = box.vector3("min");
  const Eigen::Vector3d hi = box.vector3("max");
  if (!((hi - lo).array() > 0).all()) {
    box.fail(fmt::format("max {} must exceed min {} on every axis", fmt_vec(hi), fmt_vec(lo)));
  }
  w.box = Eigen::AlignedBox3d(lo, hi);
  w.resolution = root.positive("resolution", w.resolution);
  // The trial's map: checked here, before reading a possibly large mesh.
  try {
    GridGeometry(lo, hi, w.resolution);
  } catch (const std::invalid_argument& e) {
    root.fail(root.has("resolution") ? "resolution" : "box", e.what());
  }
  w.human_range = root.positive("human_range", w.human_range);
  w.human_fov_fraction = root.get("human_fov_fraction", w.human_fov_fraction);
  if (!(w.human_fov_fraction > 0 && w.human_fov_fraction <= 1)) {
    root.fail("human_fov_fraction", fmt::format("must be in (0, 1], got {}", w.human_fov_fraction));
  }

  const ConfigSection human = root.child("human");
  human.check_keys({"position", "yaw", "quaternion"});
  const Eigen::Vector3d pos = human.vector3("position");
  // Checked here, before reading a possibly large mesh.
  if (!w.box.contains(pos)) {
    human.fail("position", fmt::format("{} lies outside the map box {} - {}", fmt_vec(pos), fmt_vec(lo), fmt_vec(hi)));
  }
  if (human.has("yaw") && human.has("quaternion")) human.fail("give yaw or quaternion, not both");
  if (human.has("quaternion")) {
    const std::vector<double> q = human.list<double>("quaternion", 4);  // [w, x, y, z]
    const Eigen::Quaterniond body(q[0], q[1], q[2], q[3]);
    if (!(body.norm() > 1e-9)) human.fail("quaternion", "is zero");
    w.human_pose = Eigen::Isometry3d::Identity();
    w.human_pose.linear() = body.normalized().toRotationMatrix() * body_R_camera();
    w.human_pose.translation() = pos;
  } else {
    w.human_pose = camera_pose_from_yaw(pos, human.finite("yaw", 0.0));
  }
  w.start_height = pos.z();
  w.robot_start_box = robot_start_box_around(pos, w.box);
  try {
    w.mesh = load_mesh(mesh_path, scale);
  } catch (const std::exception& e) {
    root.fail("mesh", e.what());
  }
  root.checked([&] { w.validate(); });
  return w;
}

std::string world_name_of(const ConfigFile& file) {
  return file.top_level().get("name", file.path().stem().string());
}

bool is_builtin_world_name(const std::string& name) {
  const auto& names = builtin_world_names();
  return std::find(names.begin(), names.end(), name) != names.end() || name.rfind("cave:", 0) == 0;
}

World load_world(const std::string& name_or_path) {
  const auto& names = builtin_world_names();
  if (is_builtin_world_name(name_or_path)) return make_builtin_world(name_or_path);
  const std::filesystem::path p(name_or_path);
  const std::string ext = p.extension().string();
  if (ext == ".yaml" || ext == ".yml" || std::filesystem::exists(p)) return load_world_yaml(name_or_path);
  throw std::invalid_argument(fmt::format("unknown environment '{}' (built-in: {}; or a world YAML file)",
                                          name_or_path, fmt::join(names, ", ")));
}

}  // namespace coexplore
