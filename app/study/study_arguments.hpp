#pragma once
// lapsurgie-study's command line (docs/study.md, "lapsurgie-study").

#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::study_cli {

enum class Command { help, import, export_files, report };

struct Arguments {
  Command command = Command::help;
  std::string db;
  std::optional<std::string> trials;
  std::optional<std::string> tlx;
  std::optional<std::string> format;  ///< json | markdown | csv
  std::string study = "peg-transfer";
};

/// Refused with the reason (a usage error: exit 2).
Expected<Arguments> parse_arguments(const std::vector<std::string>& args);

extern const char* const usage_text;

}  // namespace lapsurgie::study_cli
