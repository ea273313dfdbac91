// The recorded-sequence test's reference (test/recorded_sequence_test.py):
// OctoMap fed the frames of a human and a robot TUM sequence, and a saved
// map.bt compared with it cell by cell.
//
//   coexplore_octomap_reference CONFIG HUMAN_DIR ROBOT_DIR MAP_BT
//
// Every frame goes through OctoMap's own insertPointCloud (discretize off)
// in stamp order, the human's first at equal stamps, with the sensor's
// settings from CONFIG (the config file of `coexplore replay`): its hit and miss
// probabilities, the map's clamping bounds, max range (rays truncated),
// min range (nearer returns dropped, measured along the ray), downsampling
// and no-return policy (a pixel with no return is a point at 1.01 R_max +
// 1 mm on its ray, METHOD.md §1.2). Pixels are back-projected here with the
// pinhole model of camera.yaml. Prints one JSON line: the reference's cells
// inside the config's grid box, how many of them the map holds and with the
// same occupied/free state, and the map's cell count; exit 1 with a one-line
// error for bad input.
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "coexplore/experiments/replay.h"
#include "coexplore/io/sequence.h"

namespace coexplore {
namespace {

void insert_frame(octomap::OcTree& tree, const Sequence& seq, const DepthEntry& entry, const SensorConfig& sensor) {
  const std::optional<StampedPose> pose = seq.poses.at(entry.t, std::numeric_limits<double>::infinity());
  if (!pose) throw std::runtime_error(seq.dir.string() + ": no pose at t = " + std::to_string(entry.t));
  const Eigen::Isometry3d world_from_camera = pose->isometry();
  const DepthImage depth = seq.read_depth(entry);
  const Intrinsics& k = seq.camera.intrinsics;
  const double r_min = sensor.camera.min_range(), r_max = sensor.camera.max_range();
  const int step = sensor.camera.downsample();
  octomap::Pointcloud cloud;
  for (int v = 0; v < k.height; v += step) {
    for (int u = 0; u < k.width; u += step) {
      const float z = depth.at(u, v);
      const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      Eigen::Vector3d p;
      if (std::isfinite(z) && z > 0.0f) {
        p = ray * z;
        if (p.norm() < r_min) continue;
      } else if (sensor.no_return == NoReturnPolicy::kMaxRange) {
        p = ray.normalized() * (1.01 * r_max + 1e-3);
      } else {
        continue;
      }
      const Eigen::Vector3d w = world_from_camera * p;
      cloud.push_back(static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z()));
    }
  }
  const Eigen::Vector3d o = world_from_camera.translation();
  tree.setProbHit(sensor.model.p_hit);
  tree.setProbMiss(sensor.model.p_miss);
  tree.insertPointCloud(cloud, octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                                static_cast<float>(o.z())),
                        r_max, /*lazy_eval=*/false, /*discretize=*/false);
}

nlohmann::json compare(const char* config_path, const char* human_dir, const char* robot_dir, const char* map_path) {
  const ExplorerConfig config = load_replay_config(config_path).engine;
  const Sequence human = read_sequence(human_dir), robot = read_sequence(robot_dir);
  const double res = config.map.grid.resolution;
  octomap::OcTree ref(res);
  ref.setClampingThresMin(config.map.robot.model.p_min);
  ref.setClampingThresMax(config.map.robot.model.p_max);
  size_t h = 0, r = 0;
  while (h < human.frames.size() || r < robot.frames.size()) {
    const bool take_human = r == robot.frames.size() || (h < human.frames.size() && human.frames[h].t <= robot.frames[r].t);
    if (take_human) insert_frame(ref, human, human.frames[h++], config.map.human);
    else insert_frame(ref, robot, robot.frames[r++], config.map.robot);
  }

  octomap::OcTree map(res);
  if (!map.readBinary(map_path)) throw std::runtime_error(std::string(map_path) + ": not an OctoMap .bt file");
  if (std::fabs(map.getResolution() - res) > 1e-9) {
    throw std::runtime_error(std::string(map_path) + ": resolution " + std::to_string(map.getResolution()) +
                             " is not the config's " + std::to_string(res));
  }
  ref.expand();
  map.expand();
  const Eigen::Vector3d lo = config.map.grid.min, hi = config.map.grid.max;
  int64_t reference_cells = 0, outside_box = 0, in_map = 0, same_state = 0, occupied = 0, map_cells = 0;
  for (auto it = ref.begin_leafs(); it != ref.end_leafs(); ++it) {
    const octomap::point3d c = it.getCoordinate();
    const Eigen::Vector3d p(c.x(), c.y(), c.z());
    if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) {
      ++outside_box;  // the engine's map ends at the grid box, OctoMap's does not
      continue;
    }
    ++reference_cells;
    occupied += ref.isNodeOccupied(*it);
    const octomap::OcTreeNode* n = map.search(it.getKey());
    if (!n) continue;
    ++in_map;
    same_state += map.isNodeOccupied(n) == ref.isNodeOccupied(*it);
  }
  for (auto it = map.begin_leafs(); it != map.end_leafs(); ++it) ++map_cells;
  return {{"frames", {{"human", human.frames.size()}, {"robot", robot.frames.size()}}},
          {"reference_cells", reference_cells},
          {"reference_occupied", occupied},
          {"reference_outside_box", outside_box},
          {"in_map", in_map},
          {"same_state", same_state},
          {"map_cells", map_cells}};
}

}  // namespace
}  // namespace coexplore

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s CONFIG HUMAN_DIR ROBOT_DIR MAP_BT\n", argv[0]);
    return 1;
  }
  try {
    std::printf("%s\n", coexplore::compare(argv[1], argv[2], argv[3], argv[4]).dump().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coexplore_octomap_reference: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
