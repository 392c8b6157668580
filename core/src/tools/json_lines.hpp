#pragma once
// What the JSON Lines tools (lapsurgie-kin's instrument and G1 protocols)
// share: a line's parse, the "invalid" answer with its error, the echoed
// "id". Private to core/src/tools.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::tools::detail {

/// Thrown inside a line's processing; becomes an "invalid" output line.
struct InvalidLine {
  std::string message;
};

inline nlohmann::json parse_object(std::string_view line) {
  nlohmann::json document = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (document.is_discarded()) throw InvalidLine{"line is not valid JSON"};
  if (!document.is_object()) throw InvalidLine{"line must be a JSON object"};
  return document;
}

template <typename T>
T value_or_invalid(Expected<T> expected) {
  if (!expected) throw InvalidLine{expected.error().message};
  return std::move(expected).value();
}

/// {"id": the input's "id" if any, "status": status}: outputs match their inputs.
inline nlohmann::ordered_json start_output(const nlohmann::json& input, std::string_view status) {
  nlohmann::ordered_json output;
  if (input.is_object() && input.contains("id")) output["id"] = input.at("id");
  output["status"] = std::string(status);
  return output;
}

/// The answer to a line that could not be processed.
inline std::string invalid_line(std::string_view line, const std::string& message) {
  const nlohmann::json input = nlohmann::json::parse(line, nullptr, false);
  nlohmann::ordered_json output = start_output(input, "invalid");
  output["error"] = message;
  return output.dump();
}

}  // namespace lapsurgie::tools::detail
