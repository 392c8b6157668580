#pragma once
// lapsurgie-calib's command line: a command and its --options, checked
// against what the command takes.

#include <map>
#include <string>
#include <string_view>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::calib_cli {

extern const std::string_view kUsage;

struct Arguments {
  std::string command;                        ///< intrinsics | rcm | registration | help
  std::map<std::string, std::string> values;  ///< option name (no "--") → value

  [[nodiscard]] const std::string& at(const std::string& name) const { return values.at(name); }
  /// The value, or `fallback` when the option was not given.
  [[nodiscard]] std::string value_or(const std::string& name, const std::string& fallback) const;
};

/// Refuses unknown commands and options, options without a value or given
/// twice, and missing required options, naming them.
Expected<Arguments> parse_arguments(int argc, const char* const* argv);

}  // namespace lapsurgie::calib_cli
