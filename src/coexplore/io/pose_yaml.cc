#include "coexplore/io/pose_yaml.h"

#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <vector>

#include "coexplore/sensor/frames.h"

namespace coexplore {

Eigen::Isometry3d parse_pose(const ConfigSection& s) {
  s.require_present();
  if (!s.node().IsMap()) s.fail("expected a pose map with position and orientation");
  s.check_keys({"position", "orientation", "frame"});
  const Eigen::Vector3d t = s.vector3("position");

  const ConfigSection q = s.child("orientation");
  std::vector<double> wxyz;
  if (q.present() && q.node().IsMap()) {
    q.check_keys({"w", "x", "y", "z"});
    wxyz = {q.required<double>("w"), q.required<double>("x"), q.required<double>("y"), q.required<double>("z")};
  } else {
    if (q.present() && !q.node().IsSequence()) q.fail("expected [qw, qx, qy, qz] or {w, x, y, z}");
    wxyz = s.list<double>("orientation", 4);
  }
  Eigen::Quaterniond quat(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
  const double norm = quat.norm();
  if (!std::isfinite(norm)) q.fail("quaternion is not finite");
  if (norm < 1e-12) q.fail(fmt::format("quaternion [{}] has zero norm", fmt::join(wxyz, ", ")));
  quat.normalize();

  const std::string frame = s.one_of("frame", "camera", {"camera", "body"});
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = quat.toRotationMatrix();
  pose.translation() = t;
  if (frame == "body") pose.linear() = pose.linear() * body_R_camera();
  return pose;
}

Eigen::Isometry3d read_pose_file(const std::filesystem::path& path) { return parse_pose(ConfigFile(path).top_level()); }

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
