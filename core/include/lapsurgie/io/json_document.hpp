#pragma once

#include <nlohmann/json.hpp>
#include <string_view>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::io {

/// Parses a human-edited JSON document, or "<source>: not valid JSON: <why>".
Expected<nlohmann::json> parse_json_document(std::string_view text, std::string_view source);

}  // namespace lapsurgie::io
