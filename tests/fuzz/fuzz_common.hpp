#pragma once
// Shared helpers of the libFuzzer targets (README.md here).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>

namespace lapsurgie::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Targets that dispatch on the first byte: the kind and the rest.
struct Dispatch {
  std::uint8_t kind = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};
inline bool split_kind(const std::uint8_t* data, std::size_t size, unsigned kinds, Dispatch& out) {
  if (size == 0) return false;
  out.kind = static_cast<std::uint8_t>(data[0] % kinds);
  out.data = data + 1;
  out.size = size - 1;
  return true;
}

/// A directory under /dev/shm private to this process, made once per run,
/// for the loaders that take only a path.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::path("/dev/shm") / ("lapsurgie-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_dir(), ignored);
    });
    return d;
  }();
  return dir;
}

inline void write_file(const std::filesystem::path& file, std::string_view text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

/// A harness invariant broken: abort so that libFuzzer records the input.
inline void check(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
    std::abort();
  }
}

}  // namespace lapsurgie::fuzz
