#include "coexplore/io/pose_yaml.h"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/base/yaml_util.h"
#include "coexplore/sensor/frames.h"

namespace coexplore {

Eigen::Isometry3d parse_pose(const YAML::Node& node, std::string_view section) {
  if (!node || !node.IsMap()) {
    throw std::invalid_argument(fmt::format("{}: expected a pose map with position and orientation{}",
                                            section.empty() ? "pose" : section, node ? yaml_line(node) : ""));
  }
  check_keys(node, section, {"position", "orientation", "frame"});
  const YAML::Node pos = yaml_child(node, "position");
  if (pos.IsNull()) throw std::invalid_argument(fmt::format("{}: missing (required)", yaml_key_path(section, "position")));
  const Eigen::Vector3d t = yaml_vector3(pos, section, "position");

  const YAML::Node q = yaml_child(node, "orientation");
  const std::string okey = yaml_key_path(section, "orientation");
  if (q.IsNull()) throw std::invalid_argument(fmt::format("{}: missing (required)", okey));
  double w = 0, x = 0, y = 0, z = 0;
  if (q.IsSequence()) {
    if (q.size() != 4) {
      throw std::invalid_argument(fmt::format("{}: expected [qw, qx, qy, qz], got {} values{}", okey, q.size(), yaml_line(q)));
    }
    w = yaml_as<double>(q[0], section, "orientation");
    x = yaml_as<double>(q[1], section, "orientation");
    y = yaml_as<double>(q[2], section, "orientation");
    z = yaml_as<double>(q[3], section, "orientation");
  } else if (q.IsMap()) {
    check_keys(q, okey, {"w", "x", "y", "z"});
    w = get_required<double>(q, okey, "w");
    x = get_required<double>(q, okey, "x");
    y = get_required<double>(q, okey, "y");
    z = get_required<double>(q, okey, "z");
  } else {
    throw std::invalid_argument(fmt::format("{}: expected [qw, qx, qy, qz] or {{w, x, y, z}}{}", okey, yaml_line(q)));
  }
  Eigen::Quaterniond quat(w, x, y, z);
  const double norm = quat.norm();
  if (!std::isfinite(norm)) throw std::invalid_argument(fmt::format("{}: quaternion is not finite{}", okey, yaml_line(q)));
  if (norm < 1e-12) {
    throw std::invalid_argument(fmt::format("{}: quaternion [{}, {}, {}, {}] has zero norm{}", okey, w, x, y, z, yaml_line(q)));
  }
  quat.normalize();

  const std::string frame = get_or<std::string>(node, section, "frame", "camera");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = quat.toRotationMatrix();
  pose.translation() = t;
  if (frame == "body") {
    pose.linear() = pose.linear() * body_R_camera();
  } else if (frame != "camera") {
    throw std::invalid_argument(fmt::format("{}: must be camera or body, got '{}'", yaml_key_path(section, "frame"), frame));
  }
  return pose;
}

Eigen::Isometry3d read_pose_file(const std::filesystem::path& path) {
  const YAML::Node root = load_yaml_file(path);
  return with_file_context(path, [&] { return parse_pose(root, "pose"); });
}

YAML::Node pose_to_yaml(const Eigen::Isometry3d& world_from_camera) {
  YAML::Node n;
  const Eigen::Vector3d t = world_from_camera.translation();
  const Eigen::Quaterniond q(world_from_camera.linear());
  n["position"] = std::vector<double>{t.x(), t.y(), t.z()};
  n["orientation"] = std::vector<double>{q.w(), q.x(), q.y(), q.z()};
  n["frame"] = "camera";
  return n;
}

}  // namespace coexplore
