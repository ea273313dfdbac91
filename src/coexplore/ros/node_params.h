#pragma once
// Private parameters of the two nodes: a wrong type is an error, never a default.
#include <ros/node_handle.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "coexplore/experiments/replay.h"

namespace coexplore::ros1 {

/// The private parameter `name`, or `fallback` when it is not set. Throws
/// std::invalid_argument naming the parameter when it has another type.
template <typename T>
T param(const ros::NodeHandle& pnh, const std::string& name, const T& fallback) {
  T value = fallback;
  if (pnh.hasParam(name) && !pnh.getParam(name, value)) {
    throw std::invalid_argument(pnh.resolveName(name) + ": wrong type");
  }
  return value;
}

/// The file named by ~config (required), read as `coexplore replay` reads
/// it: the engine's sections, and `replay` (whose objective is the default).
/// A relative path is the node's working folder's (roslaunch's: ROS_HOME);
/// errors name the absolute path.
inline ReplayConfig replay_config_param(const ros::NodeHandle& pnh) {
  const std::string path = param<std::string>(pnh, "config", "");
  if (path.empty()) throw std::invalid_argument(pnh.resolveName("config") + " is not set (the YAML config file)");
  return load_replay_config(std::filesystem::absolute(path));
}

/// The engine's config from the file named by ~config.
inline ExplorerConfig config_param(const ros::NodeHandle& pnh) { return replay_config_param(pnh).engine; }

/// The topics of `published` named `tail` in another namespace than `ours`
/// (whose name ends in "/" + tail): where a publisher that missed the node's
/// namespace sends.
inline std::vector<std::string> similar_topics(const std::vector<std::string>& published, const std::string& ours,
                                               const std::string& tail) {
  std::vector<std::string> out;
  for (const std::string& t : published) {
    if (t != ours && t.size() > tail.size() && t.ends_with(tail) && t[t.size() - tail.size() - 1] == '/') out.push_back(t);
  }
  return out;
}

}  // namespace coexplore::ros1
