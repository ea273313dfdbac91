#include "coexplore/base/yaml_util.h"

#include <cmath>
#include <fmt/ranges.h>

#include "coexplore/base/parse_util.h"

namespace coexplore {

std::string yaml_key_path(std::string_view section, std::string_view key) {
  if (section.empty()) return std::string(key);
  if (key.empty()) return std::string(section);
  return fmt::format("{}.{}", section, key);
}

std::string yaml_line(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  if (m.is_null() || m.line < 0) return "";
  return fmt::format(" (line {})", m.line + 1);
}

YAML::Node yaml_child(const YAML::Node& node, std::string_view key) {
  if (!node || !node.IsMap()) return YAML::Node();
  const YAML::Node v = node[std::string(key)];
  return v ? v : YAML::Node();
}

namespace {
template <class Allowed>
void check_keys_impl(const YAML::Node& node, std::string_view section, const Allowed& allowed) {
  if (!node || node.IsNull()) return;
  if (!node.IsMap()) {
    throw std::invalid_argument(fmt::format("{}: expected a map of settings{}",
                                            section.empty() ? "top level" : section, yaml_line(node)));
  }
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || key == a;
    if (!ok) {
      throw std::invalid_argument(fmt::format("unknown key '{}' in section '{}'{} (allowed: {})", key,
                                              section.empty() ? "top level" : section, yaml_line(kv.first),
                                              fmt::join(allowed, ", ")));
    }
  }
}
}  // namespace

void check_keys(const YAML::Node& node, std::string_view section, std::initializer_list<std::string_view> allowed) {
  check_keys_impl(node, section, allowed);
}

void check_keys(const YAML::Node& node, std::string_view section, const std::set<std::string>& allowed) {
  check_keys_impl(node, section, allowed);
}

double get_positive(const YAML::Node& node, std::string_view section, std::string_view key, double fallback) {
  const double v = get_or<double>(node, section, key, fallback);
  if (!(v > 0.0 && std::isfinite(v))) {
    throw std::invalid_argument(fmt::format("{}: must be a positive number, got {}{}", yaml_key_path(section, key), v,
                                            yaml_line(yaml_child(node, key))));
  }
  return v;
}

Eigen::Vector3d yaml_vector3(const YAML::Node& value, std::string_view section, std::string_view key) {
  if (!value || !value.IsSequence() || value.size() != 3) {
    throw std::invalid_argument(
        fmt::format("{}: expected a list of three numbers [x, y, z]{}", yaml_key_path(section, key), yaml_line(value)));
  }
  Eigen::Vector3d v;
  for (int a = 0; a < 3; ++a) {
    v[a] = yaml_as<double>(value[a], section, key);
    if (!std::isfinite(v[a])) {
      throw std::invalid_argument(fmt::format("{}: value {} is not finite{}", yaml_key_path(section, key), v[a], yaml_line(value)));
    }
  }
  return v;
}

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  const std::string text = io_detail::read_whole_file(path);
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(fmt::format("{}: YAML syntax error at line {}, column {}: {}", path.string(), e.mark.line + 1,
                                         e.mark.column + 1, e.msg));
  }
}

ConfigFile::ConfigFile(const std::filesystem::path& path) : path_(path), root_(load_yaml_file(path)) {
  if (root_.IsNull()) root_ = YAML::Node(YAML::NodeType::Map);
  if (!root_.IsMap()) throw std::invalid_argument(fmt::format("{}: expected a map of sections at the top level", path.string()));
}

YAML::Node ConfigFile::section(std::string_view name) {
  known_.insert(std::string(name));
  return yaml_child(root_, name);
}

void ConfigFile::finish() const {
  for (const auto& kv : root_) {
    const std::string key = kv.first.Scalar();
    if (!known_.count(key)) {
      throw std::invalid_argument(fmt::format("{}: unknown top-level key '{}'{} (known: {})", path_.string(), key,
                                              yaml_line(kv.first), fmt::join(known_, ", ")));
    }
  }
}

}  // namespace coexplore
