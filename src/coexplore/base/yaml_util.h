#pragma once
// Strict reading of YAML settings, shared by every layer that adds sections to
// the config files: unknown keys are errors naming the key and its section, and
// every value error names the section, key and line.
//
// A section is addressed by a dotted name ("robot", "robot.occupancy") used in
// messages only. Typical use in a section parser:
//
//   check_keys(node, "planning", {"rate_hz", "primitives"});
//   p.rate_hz = get_or(node, "planning", "rate_hz", p.rate_hz);

#include <Eigen/Core>
#include <filesystem>
#include <fmt/format.h>
#include <initializer_list>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <yaml-cpp/yaml.h>

namespace coexplore {

/// "section.key" ("key" when section is empty).
std::string yaml_key_path(std::string_view section, std::string_view key);

/// " (line N)" for a node read from a file, "" otherwise.
std::string yaml_line(const YAML::Node& node);

/// Throws std::invalid_argument unless `node` is a map (or null, meaning empty)
/// whose keys are all in `allowed`; the message names the first unknown key, its
/// section and the allowed keys.
void check_keys(const YAML::Node& node, std::string_view section,
                std::initializer_list<std::string_view> allowed);
/// The same with a runtime set of allowed keys.
void check_keys(const YAML::Node& node, std::string_view section, const std::set<std::string>& allowed);

/// A human name for the types read from YAML, used in messages.
template <class T>
constexpr const char* yaml_type_name() {
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else return "a value of another type";
}

/// Converts a node to T, or throws std::invalid_argument naming section.key,
/// the expected type and the line.
template <class T>
T yaml_as(const YAML::Node& value, std::string_view section, std::string_view key) {
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(fmt::format("{}: expected {}{}", yaml_key_path(section, key),
                                            yaml_type_name<T>(), yaml_line(value)));
  }
}

/// node[key] read without modifying `node`; a null node (never an invalid one)
/// when the key is absent, so that the result can be indexed further.
YAML::Node yaml_child(const YAML::Node& node, std::string_view key);

/// node[key] converted to T, or `fallback` when the key is absent.
template <class T>
T get_or(const YAML::Node& node, std::string_view section, std::string_view key, const T& fallback) {
  const YAML::Node v = yaml_child(node, key);
  if (v.IsNull()) return fallback;
  return yaml_as<T>(v, section, key);
}

/// node[key] converted to T; throws std::invalid_argument "missing key" if absent.
template <class T>
T get_required(const YAML::Node& node, std::string_view section, std::string_view key) {
  const YAML::Node v = yaml_child(node, key);
  if (v.IsNull()) {
    throw std::invalid_argument(fmt::format("{}: missing (required){}", yaml_key_path(section, key), yaml_line(node)));
  }
  return yaml_as<T>(v, section, key);
}

/// A finite number > 0 from node[key] (or `fallback` when absent).
double get_positive(const YAML::Node& node, std::string_view section, std::string_view key, double fallback);

/// A sequence of exactly three finite numbers, e.g. [x, y, z].
Eigen::Vector3d yaml_vector3(const YAML::Node& value, std::string_view section, std::string_view key);

/// Loads a YAML file; std::runtime_error "PATH: no such file" or
/// "PATH: YAML syntax error at line L, column C: ...".
YAML::Node load_yaml_file(const std::filesystem::path& path);

/// Calls fn(); rethrows any std::exception as std::invalid_argument prefixed with
/// "PATH: " so that errors from section parsers name the file.
template <class F>
auto with_file_context(const std::filesystem::path& path, F&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const std::exception& e) {
    throw std::invalid_argument(fmt::format("{}: {}", path.string(), e.what()));
  }
}

/// A config file shared by several layers: each reads its own top-level
/// sections through section(); finish() then rejects any top-level key that no
/// one read or allowed, naming it. Errors from the parsers can be given the file
/// name with with_file_context(path(), ...).
class ConfigFile {
 public:
  /// Loads the file (errors as load_yaml_file); the top level must be a map.
  explicit ConfigFile(const std::filesystem::path& path);

  const std::filesystem::path& path() const { return path_; }
  /// The folder relative paths inside the file are resolved against.
  std::filesystem::path folder() const { return path_.parent_path(); }
  const YAML::Node& root() const { return root_; }
  /// The named top-level section, or a null node when absent; marks it as known.
  YAML::Node section(std::string_view name);
  bool has(std::string_view name) const { return bool(root_[std::string(name)]); }
  /// Declares a top-level section that someone else reads (finish() accepts it).
  void allow(std::string_view name) { known_.insert(std::string(name)); }
  /// Throws std::invalid_argument "PATH: unknown top-level key 'k' (known: ...)".
  void finish() const;

 private:
  std::filesystem::path path_;
  YAML::Node root_;
  std::set<std::string> known_;
};

}  // namespace coexplore
