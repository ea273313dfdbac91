#pragma once
// Strict reading of YAML config files: one loader (ConfigFile) and one section
// reader (ConfigSection) that every layer's section parser is written against,
// so that a mistake in any config file reads the same way:
//
//   FILE:LINE: section.key: problem
//   e.g.  cfg.yaml:4: robot.occupancy.p_hot: unknown key (allowed: p_hit, p_miss, p_min, p_max)
//
// FILE is left out for YAML read from a string; LINE (1-based, the line of the
// offending key or value) when there is no node to point at, such as a key
// missing at the top level or a missing file; section.key for a problem of the
// whole document, such as a YAML syntax error. Every error is a ConfigError,
// which is a std::invalid_argument.
//
// A section parser reads its keys through the section it is given:
//
//   PlannerConfig parse_planning(const ConfigSection& s) {
//     s.check_keys({"rate_hz", "primitives"});
//     PlannerConfig c;
//     c.rate_hz = s.positive("rate_hz", c.rate_hz);
//     c.primitives = parse_primitives(s.child("primitives"));
//     s.checked([&] { c.validate(); });
//     return c;
//   }
//
// A key that is absent and a key whose value is empty (null) both mean "not
// given": get() returns its fallback, required() fails.

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace coexplore {

/// The one error of config reading: what() is "FILE:LINE: section.key: problem",
/// with empty parts and their separators left out.
class ConfigError : public std::invalid_argument {
 public:
  /// `file` is "" for YAML from a string, `line` 1-based or 0 when unknown,
  /// `key_path` the dotted key ("" for the whole document).
  ConfigError(std::string_view file, int line, std::string_view key_path, std::string_view problem);
};

/// A human name for the types read from YAML, used in messages: "a number",
/// or with `plural` (for the elements of a list) "numbers".
template <class T>
constexpr const char* config_type_name(bool plural = false) {
  if constexpr (std::is_same_v<T, bool>) return plural ? "true or false values" : "true or false";
  else if constexpr (std::is_integral_v<T>) return plural ? "integers" : "an integer";
  else if constexpr (std::is_floating_point_v<T>) return plural ? "numbers" : "a number";
  else if constexpr (std::is_same_v<T, std::string>) return plural ? "strings" : "a string";
  else return plural ? "values of another type" : "a value of another type";
}

namespace config_detail {
template <class T>
struct IsStdVector : std::false_type {};
template <class T>
struct IsStdVector<std::vector<T>> : std::true_type {};
}  // namespace config_detail

/// One section of a config (a YAML map, or absent), the dotted name it is
/// known by in messages and the file it came from. Cheap to copy; it shares
/// the document with the ConfigFile it came from and outlives it safely.
class ConfigSection {
 public:
  /// `node` named `path` ("robot.occupancy", "" for the whole document) from
  /// `file` ("" for a string); `line` (1-based, 0 unknown) locates the section
  /// itself, e.g. in "missing (required)" for one of its keys.
  ConfigSection(YAML::Node node, std::string path, std::string file, int line);

  /// Parses `text` as one section named `path` (of any YAML type), for YAML
  /// built in code and tests.
  static ConfigSection from_string(std::string_view text, std::string path);

  /// The section's YAML, for sections that may be a scalar or a list instead of a map.
  const YAML::Node& node() const { return node_; }
  /// The dotted name messages give the section ("" for the whole document).
  const std::string& path() const { return path_; }
  /// The file messages name ("" for YAML from a string).
  const std::string& file() const { return file_; }
  /// The section's own line (1-based; 0 when unknown or absent at the top level).
  int line() const { return line_; }
  /// Whether the section was given with a value (not absent, not null).
  bool present() const { return node_ && !node_.IsNull(); }
  /// Fails "missing (required)" unless the section is present.
  void require_present() const {
    if (!present()) fail_missing("");
  }
  /// Whether `key` is given with a non-null value.
  bool has(std::string_view key) const;

  /// Fails unless the section is a map (or not present) whose keys are all in
  /// `allowed` and none of them repeated; names the first bad key and the allowed ones.
  void check_keys(std::initializer_list<std::string_view> allowed) const;
  /// The same with a list built at run time.
  void check_keys(const std::vector<std::string_view>& allowed) const;

  /// The sub-section under `key` (absent when the key is), named path.key.
  ConfigSection child(std::string_view key) const;

  /// node[key] as T, or `fallback` when not given. T is a scalar type,
  /// std::string or a std::vector of those.
  template <class T>
  T get(std::string_view key, const T& fallback) const {
    const std::optional<YAML::Node> v = value(key);
    return v ? convert<T>(*v, key) : fallback;
  }
  /// node[key] as T; fails "missing (required)" when not given.
  template <class T>
  T required(std::string_view key) const {
    const std::optional<YAML::Node> v = value(key);
    if (!v) fail_missing(key);
    return convert<T>(*v, key);
  }
  /// The section's own value as T (for a section that may be a scalar).
  template <class T>
  T as() const {
    require_present();
    return convert<T>(node_, "");
  }
  /// A finite number (or `fallback` when not given).
  double finite(std::string_view key, double fallback) const;
  /// A finite number > 0 (or `fallback` when not given).
  double positive(std::string_view key, double fallback) const;
  /// A required list of exactly `size` values of T; floating-point values must be finite.
  template <class T>
  std::vector<T> list(std::string_view key, size_t size) const {
    const std::optional<YAML::Node> v = value(key);
    if (!v) fail_missing(key);
    check_list(*v, key, size, config_type_name<T>(true));
    std::vector<T> out;
    for (const YAML::Node& e : *v) out.push_back(element<T>(e, key));
    return out;
  }
  /// A required [x, y, z] of finite numbers.
  Eigen::Vector3d vector3(std::string_view key) const;
  /// A string that must be one of `options` (or `fallback` when not given).
  std::string one_of(std::string_view key, std::string_view fallback,
                     std::initializer_list<std::string_view> options) const;
  /// The value of the option named by node[key] (or `fallback` when not given),
  /// e.g. choice("unknown", kBlocked, {{"blocked", kBlocked}, {"free", kFree}}).
  template <class E>
  E choice(std::string_view key, E fallback, std::initializer_list<std::pair<std::string_view, E>> options) const {
    const std::optional<YAML::Node> v = value(key);
    if (!v) return fallback;
    const std::string name = convert<std::string>(*v, key);
    std::vector<std::string_view> names;
    for (const auto& [n, e] : options) {
      if (n == name) return e;
      names.push_back(n);
    }
    fail_option(*v, key, name, names);
  }

  /// Throws the ConfigError "FILE:LINE: path.key: problem", LINE being the
  /// line of the value of `key` if given, else the section's.
  [[noreturn]] void fail(std::string_view key, std::string_view problem) const;
  /// Throws the ConfigError "FILE:LINE: path: problem" about the section itself.
  [[noreturn]] void fail(std::string_view problem) const;
  /// Calls fn() and returns its result; a std::invalid_argument from it that is
  /// not already a ConfigError (a struct's validate(), a constructor checking
  /// its arguments) is rethrown about this section.
  template <class F>
  decltype(auto) checked(F&& fn) const {
    try {
      return std::forward<F>(fn)();
    } catch (const ConfigError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
  }

 private:
  // Fails unless the (present) section is a map.
  void require_map() const;
  // node[key] when given (non-null); fails if the section is neither a map nor absent.
  std::optional<YAML::Node> value(std::string_view key) const;
  // The line of `key` in this map (1-based), or the section's line when absent.
  int key_line(std::string_view key) const;
  std::string key_path(std::string_view key) const;
  [[noreturn]] void fail_at(const YAML::Node& node, std::string_view key, std::string_view problem) const;
  [[noreturn]] void fail_missing(std::string_view key) const;
  [[noreturn]] void fail_type(const YAML::Node& node, std::string_view key, const char* expected) const;
  [[noreturn]] void fail_option(const YAML::Node& node, std::string_view key, std::string_view got,
                                const std::vector<std::string_view>& options) const;
  void check_list(const YAML::Node& node, std::string_view key, size_t size, const char* elements) const;
  void check_finite(const YAML::Node& node, std::string_view key, double v) const;

  template <class T>
  T element(const YAML::Node& e, std::string_view key) const {
    const T v = convert<T>(e, key);
    if constexpr (std::is_floating_point_v<T>) check_finite(e, key, v);
    return v;
  }
  template <class T>
  T convert(const YAML::Node& v, std::string_view key) const {
    if constexpr (config_detail::IsStdVector<T>::value) {
      using E = typename T::value_type;
      check_list(v, key, 0, config_type_name<E>(true));
      T out;
      for (const YAML::Node& e : v) out.push_back(convert<E>(e, key));
      return out;
    } else {
      // yaml-cpp reads a list or a map "as a string" with a bare "bad conversion".
      if (!v.IsScalar()) fail_type(v, key, config_type_name<T>());
      try {
        return v.as<T>();
      } catch (const YAML::Exception&) {
        fail_type(v, key, config_type_name<T>());
      }
    }
  }

  YAML::Node node_;
  std::string path_;
  std::string file_;
  int line_ = 0;
};

/// A config file shared by several layers: each reads its own top-level
/// sections through section(); finish() then rejects any top-level key that no
/// one read or allowed. Files that hold one struct (a world, an observation,
/// a pose) are read whole through top_level().
class ConfigFile {
 public:
  /// Loads the file; a missing file, a YAML syntax error or a top level that
  /// is not a map throws a ConfigError.
  explicit ConfigFile(const std::filesystem::path& path);
  /// A config read from a string (messages then carry no file name).
  static ConfigFile from_string(std::string_view text);

  const std::filesystem::path& path() const { return path_; }
  /// The folder relative paths inside the file are resolved against.
  std::filesystem::path folder() const { return path_.parent_path(); }
  /// The document, e.g. for a fingerprint of what was read.
  const YAML::Node& root() const { return root_; }
  /// The whole document as a section with an empty name.
  ConfigSection top_level() const;
  /// The named top-level section (absent if not in the file); marks it as known.
  ConfigSection section(std::string_view name);
  /// Whether the file has the top-level key `name`.
  bool has(std::string_view name) const { return bool(root_[std::string(name)]); }
  /// Declares a top-level section that someone else reads (finish() accepts it).
  void allow(std::string_view name) { known_.insert(std::string(name)); }
  /// Fails "FILE:LINE: key: unknown top-level key (known: ...)" for the first
  /// top-level key not read through section() nor allowed.
  void finish() const;

 private:
  ConfigFile(std::filesystem::path path, std::string_view text);

  std::filesystem::path path_;
  YAML::Node root_;
  std::set<std::string> known_;
};

/// Loads `path`, reads it with parse(ConfigFile&) and returns the result once
/// finish() has found no top-level key that the parser left unread.
template <class Parse>
auto load_config_file(const std::filesystem::path& path, Parse&& parse) {
  ConfigFile file(path);
  auto result = std::forward<Parse>(parse)(file);
  file.finish();
  return result;
}

}  // namespace coexplore
