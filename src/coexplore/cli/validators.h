#pragma once
// Option checks shared by the subcommands, with messages that say what was expected.

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <string>

namespace coexplore::cli {

/// A whole number >= 0 in digits only: "-1" must not wrap to 2^64 - 1.
inline CLI::Validator whole_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        unsigned long long v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
          return "expected a whole number >= 0, got '" + s + "'";
        }
        return "";
      },
      "UINT");
}

/// A finite number > 0.
inline CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !(v > 0 && std::isfinite(v))) {
          return "expected a positive number, got '" + s + "'";
        }
        return "";
      },
      "POSITIVE");
}

}  // namespace coexplore::cli
