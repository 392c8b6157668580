#include "lapsurgie/io/json_document.hpp"

#include <string>

namespace lapsurgie::io {

Expected<nlohmann::json> parse_json_document(std::string_view text, std::string_view source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& error) {
    return Error{std::string(source) + ": not valid JSON: " + error.what()};
  }
}

}  // namespace lapsurgie::io
