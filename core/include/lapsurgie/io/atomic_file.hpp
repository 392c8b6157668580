#pragma once
// Writing a file so that readers see the old version or the whole new one,
// never a truncated one: reports and calibration files outlive the process
// that wrote them and are read after a crash or a power cut.

#include <filesystem>
#include <string_view>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::io {

/// Permissions of the new file (before the process's umask).
enum class FileAccess {
  shared,      ///< 0644: reports, calibration files
  owner_only,  ///< 0600
};

/// Replaces `file` with `bytes` atomically: a new temporary file in the same
/// directory (O_CREAT | O_EXCL | O_NOFOLLOW, so an existing file or a planted
/// link is never opened), every byte written, fsync, close, rename over
/// `file`, fsync of the directory. Refused up front: an empty file name, a
/// missing directory, a directory under /dev, and an existing `file` that is
/// not a regular file (a symbolic link, a device such as /dev/full, a pipe, a
/// directory), so nothing is replaced that the caller did not mean.
/// On failure the temporary file is removed and the error names `file`, the
/// step and the system's reason (strerror).
Expected<std::filesystem::path> write_file_atomically(const std::filesystem::path& file,
                                                      std::string_view bytes,
                                                      FileAccess access = FileAccess::shared);

/// The up-front checks of write_file_atomically alone, for a tool to refuse
/// an output path before it runs rather than after (e.g. `--report`).
Expected<std::filesystem::path> check_atomic_target(const std::filesystem::path& file);

}  // namespace lapsurgie::io
