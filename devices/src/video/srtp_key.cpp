#include "lapsurgie/devices/video/srtp_key.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string_view>

namespace lapsurgie::devices::video {

namespace {

constexpr std::size_t kHexDigits = 2 * SrtpKey::kBytes;
constexpr const char* kFormatRule =
    "an SRTP key file must be one line of exactly 60 hex digits (30 bytes: the AES-128 master key and "
    "the master salt)";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string errno_text(int error) { return std::strerror(error); }

std::string octal_mode(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof(text), "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

// Closes the descriptor on every path.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

Expected<bool> write_all(int fd, std::string_view text) {
  while (!text.empty()) {
    const ssize_t written = ::write(fd, text.data(), text.size());
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return Error{errno_text(errno)};
    text.remove_prefix(static_cast<std::size_t>(written));
  }
  return true;
}

}  // namespace

Expected<SrtpKey> load_srtp_key(const std::string& path) {
  Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY)};
  if (file.fd < 0) return Error{path + ": cannot read the SRTP key file: " + errno_text(errno)};
  struct stat status{};
  if (::fstat(file.fd, &status) != 0) return Error{path + ": " + errno_text(errno)};
  if (!S_ISREG(status.st_mode)) return Error{path + ": an SRTP key file must be a regular file"};
  if ((status.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    return Error{path + ": an SRTP key file must be readable by its owner only (mode 0600 or stricter; it is " +
                 octal_mode(status.st_mode) + "): chmod 600 " + path};
  }
  // Read a little more than a valid file holds, to tell a longer one.
  char buffer[kHexDigits + 16];
  std::size_t size = 0;
  while (size < sizeof(buffer)) {
    const ssize_t got = ::read(file.fd, buffer + size, sizeof(buffer) - size);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return Error{path + ": cannot read the SRTP key file: " + errno_text(errno)};
    if (got == 0) break;
    size += static_cast<std::size_t>(got);
  }
  std::string_view text(buffer, size);
  if (!text.empty() && text.back() == '\n') text.remove_suffix(1);
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  SrtpKey key;
  const auto wipe = [&] {
    std::memset(buffer, 0, sizeof(buffer));
    key.bytes.fill(0);
  };
  if (text.size() != kHexDigits) {
    const std::string length = size >= sizeof(buffer) ? "more than " + std::to_string(kHexDigits + 2)
                                                      : std::to_string(text.size());
    wipe();
    return Error{path + ": " + kFormatRule + "; it has " + length + " characters"};
  }
  for (std::size_t i = 0; i < SrtpKey::kBytes; ++i) {
    const int high = hex_value(text[2 * i]);
    const int low = hex_value(text[2 * i + 1]);
    if (high < 0 || low < 0) {
      const std::size_t column = 1 + 2 * i + (high < 0 ? 0 : 1);
      wipe();
      return Error{path + ": " + kFormatRule + "; character " + std::to_string(column) + " is not a hex digit"};
    }
    key.bytes[i] = static_cast<std::uint8_t>(high * 16 + low);
  }
  std::memset(buffer, 0, sizeof(buffer));
  return key;
}

std::string keystore_srtp_key_path(const std::string& keystore_dir) {
  std::string dir = keystore_dir;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  return dir + "/video/srtp.key";
}

Expected<std::string> random_srtp_key_text() {
  std::uint8_t bytes[SrtpKey::kBytes];
  std::size_t got = 0;
  while (got < sizeof(bytes)) {
    const ssize_t n = ::getrandom(bytes + got, sizeof(bytes) - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return Error{"getrandom: " + errno_text(errno)};
    got += static_cast<std::size_t>(n);
  }
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string text;
  text.reserve(kHexDigits + 1);
  for (const std::uint8_t byte : bytes) {
    text += kDigits[byte >> 4];
    text += kDigits[byte & 0x0f];
  }
  text += '\n';
  std::memset(bytes, 0, sizeof(bytes));
  return text;
}

Expected<std::string> ensure_keystore_srtp_key(const std::string& keystore_dir) {
  struct stat status{};
  if (keystore_dir.empty() || ::stat(keystore_dir.c_str(), &status) != 0 || !S_ISDIR(status.st_mode)) {
    return Error{"keystore " + keystore_dir + ": not a directory (create it with lapsurgie-pki)"};
  }
  const std::string path = keystore_srtp_key_path(keystore_dir);
  const std::string dir = path.substr(0, path.size() - std::strlen("/srtp.key"));
  if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) {
    return Error{dir + ": cannot create the keystore's video directory: " + errno_text(errno)};
  }
  if (::access(path.c_str(), F_OK) == 0) {
    auto key = load_srtp_key(path);
    if (!key) return key.error();
    return path;
  }
  // Write a private temporary file in full, then link it in: the key file
  // appears whole, and link() never replaces a key another process made.
  std::string temporary = dir + "/.srtp.key.XXXXXX";
  Fd file{::mkstemp(temporary.data())};
  if (file.fd < 0) return Error{dir + ": cannot create the SRTP key file: " + errno_text(errno)};
  auto unlink_temporary = [&] { ::unlink(temporary.c_str()); };
  auto text = random_srtp_key_text();
  if (!text) {
    unlink_temporary();
    return text.error();
  }
  std::string key_text = std::move(text).value();
  auto written = ::fchmod(file.fd, 0600) == 0 ? write_all(file.fd, key_text) : Expected<bool>(Error{errno_text(errno)});
  std::memset(key_text.data(), 0, key_text.size());
  if (written && ::fsync(file.fd) != 0) written = Error{errno_text(errno)};
  if (!written) {
    unlink_temporary();
    return Error{path + ": cannot write the SRTP key file: " + written.error().message};
  }
  const int linked = ::link(temporary.c_str(), path.c_str());
  const int link_error = errno;
  unlink_temporary();
  if (linked != 0 && link_error != EEXIST) {
    return Error{path + ": cannot create the SRTP key file: " + errno_text(link_error)};
  }
  if (Fd directory{::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)}; directory.fd >= 0) {
    ::fsync(directory.fd);
  }
  auto key = load_srtp_key(path);  // ours, or the one another process linked first
  if (!key) return key.error();
  return path;
}

}  // namespace lapsurgie::devices::video
