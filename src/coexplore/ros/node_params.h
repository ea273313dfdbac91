#pragma once
// Private parameters of the two nodes: a wrong type is an error, never a default.
#include <ros/node_handle.h>

#include <stdexcept>
#include <string>

#include "coexplore/engine/explorer_config.h"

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

/// The engine's config from the file named by ~config (required).
inline ExplorerConfig config_param(const ros::NodeHandle& pnh) {
  const std::string path = param<std::string>(pnh, "config", "");
  if (path.empty()) throw std::invalid_argument(pnh.resolveName("config") + " is not set (the YAML config file)");
  return load_explorer_config(path);
}

}  // namespace coexplore::ros1
