// The console configuration file (core teleop parse_config): every key,
// range and profile reference, and the neutral-tip reachability check.
#include "fuzz_common.hpp"
#include "fuzz_paths.hpp"
#include "lapsurgie/teleop/config_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Relative profile paths resolve against the shipped configuration's directory.
  static const std::filesystem::path base = LAPSURGIE_FUZZ_SOURCE_DIR "/resources/config";
  (void)lapsurgie::teleop::parse_config(lapsurgie::fuzz::as_text(data, size), "fuzz-console.json", base);
  return 0;
}
