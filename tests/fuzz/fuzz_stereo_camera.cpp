// The simulator's stereo camera file (core sim parse_stereo_camera); what
// it accepts must survive its own writer (the file form reads back).
#include "fuzz_common.hpp"
#include "lapsurgie/sim/stereo_camera.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace sim = lapsurgie::sim;
  auto camera = sim::parse_stereo_camera(lapsurgie::fuzz::as_text(data, size), "fuzz-camera.json");
  if (!camera) return 0;
  lapsurgie::fuzz::check(sim::find_stereo_camera_violation(*camera).empty(), "an accepted camera has a violation");
  auto again = sim::parse_stereo_camera(sim::stereo_camera_to_json(*camera), "round-trip");
  lapsurgie::fuzz::check(static_cast<bool>(again), "an accepted camera's own file form is refused");
  return 0;
}
