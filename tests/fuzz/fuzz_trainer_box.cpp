// The simulator's trainer-box file (core sim parse_trainer_box).
#include "fuzz_common.hpp"
#include "lapsurgie/sim/trainer_box.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)lapsurgie::sim::parse_trainer_box(lapsurgie::fuzz::as_text(data, size), "fuzz-trainer-box.json");
  return 0;
}
