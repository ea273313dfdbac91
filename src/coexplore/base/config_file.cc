#include "coexplore/base/config_file.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "coexplore/base/parse_util.h"

namespace coexplore {
namespace {

std::string compose(std::string_view file, int line, std::string_view key_path, std::string_view problem) {
  std::string out(file);
  if (line > 0) out += out.empty() ? fmt::format("{}", line) : fmt::format(":{}", line);
  for (std::string_view part : {key_path, problem}) {
    if (part.empty()) continue;
    if (!out.empty()) out += ": ";
    out += part;
  }
  return io_detail::escape_control(out);  // one line whatever the file holds: a quoted value may span lines
}

// 1-based line of a node read from YAML text, or `fallback` for a node built in code.
int line_of(const YAML::Node& node, int fallback) {
  const YAML::Mark m = node.Mark();
  return m.is_null() || m.line < 0 ? fallback : m.line + 1;
}

// What a value is, for "expected X, got Y".
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return fmt::format("'{}'", node.Scalar());
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    default: return "nothing";
  }
}

// "a, b or c"
std::string alternatives(const std::vector<std::string_view>& names) {
  if (names.size() < 2) return fmt::format("{}", fmt::join(names, ""));
  const std::vector<std::string_view> head(names.begin(), names.end() - 1);
  return fmt::format("{} or {}", fmt::join(head, ", "), names.back());
}

// The document in `text`; a syntax error is a ConfigError at its line.
YAML::Node parse_yaml(const std::string& file, std::string_view text) {
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    // yaml-cpp marks an unclosed bracket at the end of the text, past its last line.
    const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + (text.ends_with('\n') ? 0 : 1);
    const int line = std::clamp(e.mark.line + 1, 1, std::max(lines, 1));
    throw ConfigError(file, line, "", fmt::format("YAML syntax error: {}", e.msg));
  }
}

}  // namespace

ConfigError::ConfigError(std::string_view file, int line, std::string_view key_path, std::string_view problem)
    : std::invalid_argument(compose(file, line, key_path, problem)) {}

ConfigSection::ConfigSection(YAML::Node node, std::string path, std::string file, int line)
    : node_(std::move(node)), path_(std::move(path)), file_(std::move(file)), line_(line) {}

ConfigSection ConfigSection::from_string(std::string_view text, std::string path) {
  return ConfigSection(parse_yaml("", text), std::move(path), "", 0);
}

std::string ConfigSection::key_path(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return fmt::format("{}.{}", path_, key);
}

void ConfigSection::require_map() const {
  if (!node_.IsMap()) fail_at(node_, "", fmt::format("expected a map of settings, got {}", describe(node_)));
}

std::optional<YAML::Node> ConfigSection::value(std::string_view key) const {
  if (!present()) return std::nullopt;
  require_map();
  const YAML::Node v = node_[std::string(key)];
  if (!v || v.IsNull()) return std::nullopt;
  return v;
}

int ConfigSection::key_line(std::string_view key) const {
  if (present() && node_.IsMap()) {
    for (const auto& kv : node_) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) return line_of(kv.first, line_);
    }
  }
  return line_;
}

bool ConfigSection::has(std::string_view key) const { return value(key).has_value(); }

void ConfigSection::check_keys(std::initializer_list<std::string_view> allowed) const {
  check_keys(std::vector<std::string_view>(allowed));
}

void ConfigSection::check_keys(const std::vector<std::string_view>& allowed) const {
  if (!present()) return;
  require_map();
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    const int line = line_of(kv.first, line_);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw ConfigError(file_, line, key_path(key), fmt::format("unknown key (allowed: {})", fmt::join(allowed, ", ")));
    }
    if (!seen.insert(key).second) {
      throw ConfigError(file_, line, key_path(key), fmt::format("given twice (first at line {})", key_line(key)));
    }
  }
}

ConfigSection ConfigSection::child(std::string_view key) const {
  const std::optional<YAML::Node> v = value(key);
  return ConfigSection(v ? *v : YAML::Node(), key_path(key), file_, key_line(key));
}

double ConfigSection::finite(std::string_view key, double fallback) const {
  const std::optional<YAML::Node> v = value(key);
  if (!v) return fallback;
  const double d = convert<double>(*v, key);
  check_finite(*v, key, d);
  return d;
}

double ConfigSection::positive(std::string_view key, double fallback) const {
  const std::optional<YAML::Node> v = value(key);
  if (!v) return fallback;
  const double d = convert<double>(*v, key);
  if (!(d > 0.0 && std::isfinite(d))) fail_at(*v, key, fmt::format("must be a positive number, got {}", d));
  return d;
}

Eigen::Vector3d ConfigSection::vector3(std::string_view key) const {
  const std::vector<double> v = list<double>(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::string ConfigSection::one_of(std::string_view key, std::string_view fallback,
                                  std::initializer_list<std::string_view> options) const {
  const std::optional<YAML::Node> v = value(key);
  if (!v) return std::string(fallback);
  const std::string name = convert<std::string>(*v, key);
  if (std::find(options.begin(), options.end(), name) == options.end()) fail_option(*v, key, name, options);
  return name;
}

void ConfigSection::fail(std::string_view key, std::string_view problem) const {
  const std::optional<YAML::Node> v = value(key);
  if (v) fail_at(*v, key, problem);
  throw ConfigError(file_, key_line(key), key_path(key), problem);
}

void ConfigSection::fail(std::string_view problem) const { throw ConfigError(file_, line_, path_, problem); }

void ConfigSection::fail_at(const YAML::Node& node, std::string_view key, std::string_view problem) const {
  throw ConfigError(file_, line_of(node, key.empty() ? line_ : key_line(key)), key_path(key), problem);
}

void ConfigSection::fail_missing(std::string_view key) const {
  throw ConfigError(file_, line_, key_path(key), "missing (required)");
}

void ConfigSection::fail_type(const YAML::Node& node, std::string_view key, const char* expected) const {
  fail_at(node, key, fmt::format("expected {}, got {}", expected, describe(node)));
}

void ConfigSection::fail_option(const YAML::Node& node, std::string_view key, std::string_view got,
                                const std::vector<std::string_view>& options) const {
  fail_at(node, key, fmt::format("expected {}, got '{}'", alternatives(options), got));
}

void ConfigSection::check_list(const YAML::Node& node, std::string_view key, size_t size,
                               const char* elements) const {
  if (!node.IsSequence()) {
    const std::string n = size > 0 ? fmt::format("{} ", size) : "";
    fail_type(node, key, fmt::format("a list of {}{}", n, elements).c_str());
  }
  if (size > 0 && node.size() != size) {
    fail_at(node, key, fmt::format("expected a list of {} values, got {}", size, node.size()));
  }
}

void ConfigSection::check_finite(const YAML::Node& node, std::string_view key, double v) const {
  if (!std::isfinite(v)) fail_at(node, key, fmt::format("must be a finite number, got {}", v));
}

ConfigFile::ConfigFile(std::filesystem::path path, std::string_view text)
    : path_(std::move(path)), root_(parse_yaml(path_.string(), text)) {
  if (root_.IsNull()) root_ = YAML::Node(YAML::NodeType::Map);
  if (!root_.IsMap()) {
    throw ConfigError(path_.string(), line_of(root_, 0), "",
                      fmt::format("expected a map of settings at the top level, got {}", describe(root_)));
  }
}

namespace {
std::string read_config_text(const std::filesystem::path& path) {
  try {
    return io_detail::read_whole_file(path);
  } catch (const std::runtime_error& e) {
    // read_whole_file says "PATH: problem"; keep the problem, in the one format.
    std::string_view problem = e.what();
    const std::string prefix = path.string() + ": ";
    if (problem.starts_with(prefix)) problem.remove_prefix(prefix.size());
    throw ConfigError(path.string(), 0, "", problem);
  }
}
}  // namespace

ConfigFile::ConfigFile(const std::filesystem::path& path) : ConfigFile(path, read_config_text(path)) {}

ConfigFile ConfigFile::from_string(std::string_view text) { return ConfigFile(std::filesystem::path(), text); }

ConfigSection ConfigFile::top_level() const { return ConfigSection(root_, "", path_.string(), 0); }

ConfigSection ConfigFile::section(std::string_view name) {
  known_.insert(std::string(name));
  return top_level().child(name);
}

void ConfigFile::finish() const {
  for (const auto& kv : root_) {
    const std::string key = kv.first.Scalar();
    if (!known_.count(key)) {
      throw ConfigError(path_.string(), line_of(kv.first, 0), key,
                        fmt::format("unknown top-level key (known: {})", fmt::join(known_, ", ")));
    }
  }
}

}  // namespace coexplore
