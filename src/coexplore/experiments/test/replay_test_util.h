#pragma once
// Small recorded sequences for the replay tests: a config integrating every
// pixel, a sequence writer and a camera seeing a plane ahead.

#include <string>
#include <utility>
#include <vector>

#include "coexplore/base/test/test_util.h"
#include "coexplore/experiments/replay.h"
#include "coexplore/sensor/frames.h"

namespace coexplore::testing {

// A config integrating every pixel: downsample 1, min_range 0, zeros ignored.
inline ReplayConfig every_pixel_config(const Eigen::Vector3d& min, const Eigen::Vector3d& max, double res) {
  ReplayConfig c;
  c.engine.map.grid = {min, max, res};
  const Intrinsics k{16, 12, 8.0, 8.0, 7.5, 5.5};
  c.engine.map.robot.camera = DepthCamera(k, 0.0, 5.0, 1);
  c.engine.map.human.camera = DepthCamera(k, 0.0, 10.0, 1);
  c.engine.objective.max_range = 5.0;
  c.objective = "oavi";
  return c;
}

// A sequence of `poses` (t, pose) with one image per entry of `frames`.
inline void write_sequence(const std::filesystem::path& dir, const Intrinsics& k,
                           const std::vector<std::pair<double, Eigen::Isometry3d>>& poses,
                           const std::vector<std::pair<double, DepthImage>>& frames, double scale = 0.0002) {
  SequenceWriter w(dir, {k, scale});
  for (const auto& [t, p] : poses) w.add_pose(t, p);
  for (const auto& [t, d] : frames) w.add_depth(t, d);
  w.finish();
}

// A camera 0.1 m off the origin of an 8 m grid seeing a plane 2 m ahead in
// every pixel: the small sequences of the schedule and error tests.
struct PlaneAhead {
  TempDir tmp;
  ReplayConfig config = every_pixel_config({-4, -4, -4}, {4, 4, 4}, 0.2);
  Intrinsics k = config.engine.map.robot.camera.intrinsics();
  DepthImage depth{k.width, k.height, std::vector<float>(k.width * k.height, 2.0f)};
  Eigen::Isometry3d pose = camera_pose_from_yaw({0.1, 0.1, 0.1}, 0.3);

  // Writes sequence `name`: the pose at each of `pose_stamps`, the image at each of `frame_stamps`.
  void write(const std::string& name, const std::vector<double>& pose_stamps, const std::vector<double>& frame_stamps,
             const Eigen::Isometry3d* last_pose = nullptr) {
    std::vector<std::pair<double, Eigen::Isometry3d>> poses;
    for (double t : pose_stamps) poses.emplace_back(t, pose);
    if (last_pose) poses.back().second = *last_pose;
    std::vector<std::pair<double, DepthImage>> frames;
    for (double t : frame_stamps) frames.emplace_back(t, depth);
    write_sequence(tmp / name, k, poses, frames);
  }
  ReplayResult replay(const std::string& human, const std::string& robot) const {
    return run_replay(config, read_sequence(tmp / human), read_sequence(tmp / robot));
  }
};

}  // namespace coexplore::testing
