// Where the calibration files live and how they are written (calibration_files.hpp).
#include <chrono>
#include <system_error>

#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/io/atomic_file.hpp"

namespace lapsurgie::calibration {
namespace {

Error write_error(const std::filesystem::path& file, const std::string& why) {
  return Error{file.string() + ": cannot be written: " + why};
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
  // Same rules as the reports: O_EXCL | O_NOFOLLOW temporary, fsync, rename,
  // directory fsync (lapsurgie/io/atomic_file.hpp).
  return io::write_file_atomically(file, json_text);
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
