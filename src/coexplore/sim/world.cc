#include "coexplore/sim/world.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>
#include <stdexcept>

#include "coexplore/sensor/frames.h"
#include "coexplore/sim/mesh_io.h"
#include "coexplore/sim/ray_scene.h"

namespace coexplore {

namespace {

std::string fmt_vec(const Eigen::Vector3d& v) { return fmt::format("({:g}, {:g}, {:g})", v.x(), v.y(), v.z()); }

// Rejects keys outside `allowed`, so a typo never silently becomes a default.
void check_keys(const YAML::Node& node, const std::set<std::string>& allowed, const std::string& where) {
  if (!node.IsMap()) throw std::invalid_argument(fmt::format("{} must be a mapping", where));
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      throw std::invalid_argument(fmt::format("unknown key '{}' in {} (allowed: {})", key, where,
                                              fmt::join(allowed, ", ")));
    }
  }
}

YAML::Node require(const YAML::Node& node, const char* key, const std::string& where) {
  YAML::Node v = node[key];
  if (!v) throw std::invalid_argument(fmt::format("{} is missing '{}'", where, key));
  return v;
}

double scalar(const YAML::Node& n, const std::string& what) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument(fmt::format("{} must be a finite number", what));
  }
}

Eigen::VectorXd vector(const YAML::Node& n, int size, const std::string& what) {
  if (!n.IsSequence() || static_cast<int>(n.size()) != size) {
    throw std::invalid_argument(fmt::format("{} must be a list of {} numbers", what, size));
  }
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = scalar(n[i], what);
  return v;
}

}  // namespace

double World::human_yaw() const {
  const Eigen::Vector3d axis = human_pose.linear().col(2);  // optical axis
  return std::atan2(axis.y(), axis.x());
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

World load_world_yaml(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(path)) throw std::runtime_error(fmt::format("world file '{}' does not exist", path));
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("cannot parse '{}': {}", path, e.what()));
  }
  const std::string where = fmt::format("world file '{}'", path);
  check_keys(root, {"name", "description", "mesh", "mesh_scale", "box", "resolution", "human", "human_range",
                    "human_fov_fraction"},
             where);
  World w;
  w.name = root["name"] ? root["name"].as<std::string>() : fs::path(path).stem().string();
  if (root["description"]) w.description = root["description"].as<std::string>();
  const double scale = root["mesh_scale"] ? scalar(root["mesh_scale"], "mesh_scale") : 1.0;
  const fs::path mesh_path = fs::path(path).parent_path() / require(root, "mesh", where).as<std::string>();

  const YAML::Node box = require(root, "box", where);
  check_keys(box, {"min", "max"}, where + " box");
  const Eigen::Vector3d lo = vector(require(box, "min", where + " box"), 3, "box.min");
  const Eigen::Vector3d hi = vector(require(box, "max", where + " box"), 3, "box.max");
  if (!((hi - lo).array() > 0).all()) {
    throw std::invalid_argument(fmt::format("{}: box.max {} must exceed box.min {} on every axis", where,
                                            fmt_vec(hi), fmt_vec(lo)));
  }
  w.box = Eigen::AlignedBox3d(lo, hi);
  if (root["resolution"]) w.resolution = scalar(root["resolution"], "resolution");
  if (root["human_range"]) w.human_range = scalar(root["human_range"], "human_range");
  if (root["human_fov_fraction"]) w.human_fov_fraction = scalar(root["human_fov_fraction"], "human_fov_fraction");

  const YAML::Node human = require(root, "human", where);
  check_keys(human, {"position", "yaw", "quaternion"}, where + " human");
  const Eigen::Vector3d pos = vector(require(human, "position", where + " human"), 3, "human.position");
  if (human["yaw"] && human["quaternion"]) {
    throw std::invalid_argument(fmt::format("{}: give human.yaw or human.quaternion, not both", where));
  }
  if (human["quaternion"]) {
    const Eigen::VectorXd q = vector(human["quaternion"], 4, "human.quaternion [w, x, y, z]");
    if (!(q.norm() > 1e-9)) throw std::invalid_argument(fmt::format("{}: human.quaternion is zero", where));
    const Eigen::Quaterniond body(q[0], q[1], q[2], q[3]);
    w.human_pose = Eigen::Isometry3d::Identity();
    w.human_pose.linear() = body.normalized().toRotationMatrix() * body_R_camera();
    w.human_pose.translation() = pos;
  } else {
    const double yaw = human["yaw"] ? scalar(human["yaw"], "human.yaw") : 0.0;
    w.human_pose = camera_pose_from_yaw(pos, yaw);
  }
  w.start_height = pos.z();
  w.robot_start_box = robot_start_box_around(pos, w.box);
  // Check the pose against the box before reading a possibly large mesh (a
  // one-triangle placeholder stands in for the mesh during this check).
  w.mesh.vertices.emplace_back(0, 0, 0);
  w.mesh.triangles.emplace_back(0, 0, 0);
  w.validate();
  w.mesh = load_mesh(mesh_path, scale);
  w.validate();
  return w;
}

World load_world(const std::string& name_or_path) {
  const auto& names = builtin_world_names();
  if (std::find(names.begin(), names.end(), name_or_path) != names.end() || name_or_path.rfind("cave:", 0) == 0) {
    return make_builtin_world(name_or_path);
  }
  const std::filesystem::path p(name_or_path);
  const std::string ext = p.extension().string();
  if (ext == ".yaml" || ext == ".yml" || std::filesystem::exists(p)) return load_world_yaml(name_or_path);
  throw std::invalid_argument(fmt::format("unknown environment '{}' (built-in: {}; or a world YAML file)",
                                          name_or_path, fmt::join(names, ", ")));
}

}  // namespace coexplore
