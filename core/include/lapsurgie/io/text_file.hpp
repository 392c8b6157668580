#pragma once

#include <filesystem>
#include <string>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::io {

/// The whole file as text, or "<file>: cannot be opened for reading".
Expected<std::string> read_text_file(const std::filesystem::path& file);

}  // namespace lapsurgie::io
