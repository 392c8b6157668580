// The instrument profile file (core kinematics parse_profile).
#include "fuzz_common.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)lapsurgie::kinematics::parse_profile(lapsurgie::fuzz::as_text(data, size), "fuzz-profile.json");
  return 0;
}
