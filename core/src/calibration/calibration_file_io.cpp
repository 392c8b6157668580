// Where the calibration files live and how they are written (calibration_files.hpp).
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <system_error>

#include "lapsurgie/calibration/calibration_files.hpp"

namespace lapsurgie::calibration {
namespace {

Error write_error(const std::filesystem::path& file, const std::string& why) {
  return Error{file.string() + ": cannot be written: " + why};
}

// Writes all of `text` to a new file and flushes it to the disk, so that the
// rename publishes a complete document even across a power cut.
std::string write_and_sync(const std::filesystem::path& file, const std::string& text) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return std::strerror(errno);
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      return why;
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    return why;
  }
  if (::close(fd) != 0) return std::strerror(errno);
  return {};
}

}  // namespace

Expected<std::filesystem::path> write_calibration_file(const std::filesystem::path& file,
                                                       const std::string& json_text) {
  if (file.filename().empty()) return write_error(file, "not a file name");
  const std::filesystem::path directory =
      file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) return write_error(file, "cannot create " + directory.string() + ": " + error.message());
  const std::filesystem::path temporary =
      directory / ("." + file.filename().string() + ".tmp-" + std::to_string(::getpid()));
  if (const std::string why = write_and_sync(temporary, json_text); !why.empty()) {
    std::filesystem::remove(temporary, error);
    return write_error(file, why);
  }
  std::filesystem::rename(temporary, file, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    return write_error(file, error.message());
  }
  return file;
}

std::filesystem::path intrinsics_file(const std::filesystem::path& directory, std::string_view camera) {
  return directory / ("intrinsics-" + std::string(camera) + ".json");
}

std::filesystem::path rcm_file(const std::filesystem::path& directory) { return directory / "rcm.json"; }

std::filesystem::path registration_file(const std::filesystem::path& directory) {
  return directory / "registration.json";
}

UnixMillis unix_millis_now() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace lapsurgie::calibration
