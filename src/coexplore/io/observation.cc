#include "coexplore/io/observation.h"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/io/depth_png.h"
#include "coexplore/io/point_cloud.h"
#include "coexplore/io/pose_yaml.h"
#include "coexplore/base/config_file.h"
#include "coexplore/sensor/depth_camera.h"

namespace coexplore {
namespace fs = std::filesystem;

ObservationSpec read_observation_file(const fs::path& path) { return parse_observation(ConfigFile(path)); }

ObservationSpec parse_observation(const ConfigFile& file) {
  const ConfigSection root = file.top_level();
  root.check_keys({"sensor", "pose", "cloud", "cloud_frame", "depth", "depth_scale"});
  ObservationSpec s;
  s.file = file.path();
  auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? fs::path(p) : file.folder() / p; };
  s.sensor = root.one_of("sensor", "", {"human", "robot"});
  const ConfigSection pose = root.child("pose");
  s.world_from_sensor =
      pose.present() && pose.node().IsScalar() ? read_pose_file(resolve(pose.as<std::string>())) : parse_pose(pose);
  const std::string cloud = root.get<std::string>("cloud", "");
  const std::string depth = root.get<std::string>("depth", "");
  if (cloud.empty() == depth.empty()) {
    root.fail(fmt::format("give exactly one of 'cloud' and 'depth' ({} given)", cloud.empty() ? "neither" : "both"));
  }
  if (!cloud.empty()) {
    s.cloud = resolve(cloud);
    s.cloud_in_world = root.one_of("cloud_frame", "sensor", {"sensor", "world"}) == "world";
    if (root.has("depth_scale")) root.fail("depth_scale", "only meaningful with 'depth'");
  } else {
    s.depth = resolve(depth);
    s.depth_scale = root.get("depth_scale", s.depth_scale);
    if (!valid_depth_scale(s.depth_scale)) {
      root.fail("depth_scale", fmt::format("{}, got {}", kDepthScaleRule, s.depth_scale));
    }
    if (root.has("cloud_frame")) root.fail("cloud_frame", "only meaningful with 'cloud'");
  }
  return s;
}

ObservationScan load_observation_scan(const ObservationSpec& spec, const SensorConfig& sensor) {
  ObservationScan scan;
  const Eigen::Isometry3d& pose = spec.world_from_sensor;
  scan.origin = pose.translation();
  if (!spec.depth.empty()) {
    const DepthImage image = read_depth_png(spec.depth, spec.depth_scale);
    const Intrinsics& k = sensor.camera.intrinsics();
    if (image.width != k.width || image.height != k.height) {
      throw std::runtime_error(fmt::format("{}: depth image is {} x {} but the {} camera is {} x {}", spec.depth.string(),
                                           image.width, image.height, spec.sensor.empty() ? "sensor's" : spec.sensor,
                                           k.width, k.height));
    }
    scan.points = sensor.camera.depth_to_points(image, pose, sensor.no_return);
    return scan;
  }
  PointCloud cloud = read_point_cloud(spec.cloud);
  scan.points.reserve(cloud.points.size());
  const Eigen::Isometry3f to_world = pose.cast<float>();
  const double min_range = sensor.camera.min_range();
  for (const Eigen::Vector3f& p : cloud.points) {
    if (!p.allFinite()) {
      scan.points.push_back(p);  // the integrator skips and counts it
      ++scan.nonfinite;
      continue;
    }
    const Eigen::Vector3f w = spec.cloud_in_world ? p : Eigen::Vector3f(to_world * p);
    if ((w.cast<double>() - scan.origin).norm() < min_range) {
      ++scan.below_min_range;
      continue;
    }
    scan.points.push_back(w);
  }
  return scan;
}

}  // namespace coexplore
