#include "lapsurgie/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

namespace lapsurgie::io {
namespace {

namespace fs = std::filesystem;

// Temporary names already taken (a stale file of a crashed run, a planted
// link) are skipped; this many in a row means something is wrong.
constexpr unsigned kTemporaryNameAttempts = 64;

Error failure(const fs::path& file, std::string_view step, int error_number) {
  return Error{file.string() + ": cannot be written: " + std::string(step) + ": " + std::strerror(error_number)};
}

Error refusal(const fs::path& file, std::string_view why) {
  return Error{file.string() + ": cannot be written: " + std::string(why)};
}

fs::path directory_of(const fs::path& file) { return file.has_parent_path() ? file.parent_path() : fs::path("."); }

std::string_view kind_of(mode_t mode) {
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes on every path out; close() failures are reported by the caller's
// explicit close(), not here.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  [[nodiscard]] int get() const { return fd_; }
  /// errno of a failed close, 0 on success. Not retried on EINTR: Linux has
  /// released the descriptor either way.
  int close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

/// 0, or the errno of the first failing write.
int write_all(int fd, std::string_view bytes) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return ENOSPC;  // no progress: treat as a full device rather than loop
    written += static_cast<std::size_t>(n);
  }
  return 0;
}

fs::path temporary_name(const fs::path& file, unsigned attempt) {
  static std::atomic<unsigned> counter{0};
  const unsigned serial = counter.fetch_add(1, std::memory_order_relaxed);
  return directory_of(file) / ("." + file.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                               std::to_string(serial) + "-" + std::to_string(attempt));
}

}  // namespace

Expected<fs::path> check_atomic_target(const fs::path& file) {
  const fs::path name = file.filename();
  if (name.empty() || name == "." || name == "..") return refusal(file, "not a file name");
  const fs::path directory = directory_of(file);
  struct stat status {};
  if (::stat(directory.c_str(), &status) != 0) return failure(file, "directory " + directory.string(), errno);
  if (!S_ISDIR(status.st_mode)) return refusal(file, directory.string() + " is not a directory");
  if (::lstat(file.c_str(), &status) == 0) {
    if (!S_ISREG(status.st_mode)) {
      return refusal(file, "it exists and is " + std::string(kind_of(status.st_mode)) +
                               ", which would not hold the written file");
    }
  } else if (errno != ENOENT) {
    return failure(file, "lstat", errno);
  }
  std::error_code error;
  if (fs::weakly_canonical(directory, error) == fs::path("/dev")) {
    return refusal(file, "it is in /dev, where devices live, not files");
  }
  return file;
}

Expected<fs::path> write_file_atomically(const fs::path& file, std::string_view bytes, FileAccess access) {
  if (auto checked = check_atomic_target(file); !checked) return checked;
  const mode_t mode = access == FileAccess::owner_only ? 0600 : 0644;

  fs::path temporary;
  int fd = -1;
  for (unsigned attempt = 0; attempt < kTemporaryNameAttempts && fd < 0; ++attempt) {
    temporary = temporary_name(file, attempt);
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
    if (fd < 0 && errno != EEXIST) return failure(file, "create " + temporary.string(), errno);
  }
  if (fd < 0) return refusal(file, "no free temporary name next to it (stale .tmp- files?)");
  Descriptor descriptor(fd);

  const auto abandon = [&](std::string_view step, int error_number) {
    ::unlink(temporary.c_str());
    return failure(file, step, error_number);
  };
  if (const int e = write_all(descriptor.get(), bytes); e != 0) return abandon("write", e);
  if (::fsync(descriptor.get()) != 0) return abandon("fsync", errno);
  if (const int e = descriptor.close(); e != 0) return abandon("close", e);
  if (::rename(temporary.c_str(), file.c_str()) != 0) return abandon("rename", errno);

  // The rename is durable only once the directory entry is on the disk.
  const fs::path directory = directory_of(file);
  Descriptor dir(::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.get() < 0) return failure(file, "open directory " + directory.string(), errno);
  if (::fsync(dir.get()) != 0) return failure(file, "fsync directory " + directory.string(), errno);
  if (const int e = dir.close(); e != 0) return failure(file, "close directory " + directory.string(), e);
  return file;
}

}  // namespace lapsurgie::io
