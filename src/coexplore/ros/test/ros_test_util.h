#pragma once
// Shared by the ROS layer's tests: the simulator config the launch file uses,
// the study config that runs the same trial, and a short run in the loop.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "coexplore/base/test/test_util.h"
#include "coexplore/engine/explorer_config.h"
#include "coexplore/experiments/study_config.h"

namespace coexplore::testing {

inline std::filesystem::path sim_config_path() {
  return std::filesystem::path(COEXPLORE_SOURCE_DIR) / "src/coexplore/ros/config/sim.yaml";
}

inline ExplorerConfig sim_config() { return load_explorer_config(sim_config_path()); }

/// The study config of `coexplore trial` for the same engine: config/sim.yaml
/// without its grid (the world's box), the exact image path, its resolution.
inline StudyConfig sim_study_config(const TempDir& dir, double duration_s) {
  YAML::Node doc = YAML::LoadFile(sim_config_path().string());
  const double resolution = doc["grid"]["resolution"].as<double>();
  doc.remove("grid");
  doc["preset"] = "paper_sim";
  doc["trial"]["resolution"] = resolution;
  doc["trial"]["robot_extra_downsample"] = 1;
  doc["study"]["duration_s"] = duration_s;
  const std::filesystem::path path = dir / "study.yaml";
  std::ofstream(path) << YAML::Dump(doc) << "\n";
  return load_study_config(path);
}

}  // namespace coexplore::testing
