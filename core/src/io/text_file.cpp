#include "lapsurgie/io/text_file.hpp"

#include <fstream>
#include <sstream>

namespace lapsurgie::io {

Expected<std::string> read_text_file(const std::filesystem::path& file) {
  std::ifstream stream(file);
  if (!stream) return Error{file.string() + ": cannot be opened for reading"};
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

}  // namespace lapsurgie::io
