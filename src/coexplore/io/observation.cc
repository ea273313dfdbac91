#include "coexplore/io/observation.h"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "coexplore/io/depth_png.h"
#include "coexplore/io/point_cloud.h"
#include "coexplore/io/pose_yaml.h"
#include "coexplore/base/yaml_util.h"

namespace coexplore {
namespace fs = std::filesystem;

ObservationSpec read_observation_file(const fs::path& path) {
  const YAML::Node root = load_yaml_file(path);
  return with_file_context(path, [&] {
    check_keys(root, "", {"sensor", "pose", "cloud", "cloud_frame", "depth", "depth_scale"});
    ObservationSpec s;
    s.file = path;
    const fs::path folder = path.parent_path();
    auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? fs::path(p) : folder / p; };
    s.sensor = get_or<std::string>(root, "", "sensor", "");
    if (!s.sensor.empty() && s.sensor != "human" && s.sensor != "robot") {
      throw std::invalid_argument(fmt::format("sensor: must be human or robot, got '{}'", s.sensor));
    }
    const YAML::Node pose = yaml_child(root, "pose");
    if (pose.IsNull()) throw std::invalid_argument("pose: missing (required)");
    if (pose.IsScalar()) {
      s.world_from_sensor = read_pose_file(resolve(pose.Scalar()));
    } else {
      s.world_from_sensor = parse_pose(pose, "pose");
    }
    const std::string cloud = get_or<std::string>(root, "", "cloud", "");
    const std::string depth = get_or<std::string>(root, "", "depth", "");
    if (cloud.empty() == depth.empty()) {
      throw std::invalid_argument(fmt::format("give exactly one of 'cloud' and 'depth' ({} given)", cloud.empty() ? "neither" : "both"));
    }
    if (!cloud.empty()) {
      s.cloud = resolve(cloud);
      const std::string frame = get_or<std::string>(root, "", "cloud_frame", "sensor");
      if (frame != "sensor" && frame != "world") {
        throw std::invalid_argument(fmt::format("cloud_frame: must be sensor or world, got '{}'", frame));
      }
      s.cloud_in_world = frame == "world";
      if (root["depth_scale"]) throw std::invalid_argument("depth_scale: only meaningful with 'depth'");
    } else {
      s.depth = resolve(depth);
      s.depth_scale = get_positive(root, "", "depth_scale", s.depth_scale);
      if (root["cloud_frame"]) throw std::invalid_argument("cloud_frame: only meaningful with 'cloud'");
    }
    return s;
  });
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
