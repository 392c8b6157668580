// lapsurgie-replay's input lines (core tools replay_session): a recorded
// master stream fed through the console's TeleopCycle with the shipped
// configuration. Every output line must be a single-line JSON object.
#include <nlohmann/json.hpp>

#include "fuzz_common.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/tools/replay_session.hpp"

namespace {
constexpr std::size_t kParsedOutputs = 64;
// A replay legitimately steps 30 000 cycles per line (kMaxReplayGap), which
// made this target run 18 inputs/s. Here a line may be at most 0.1 s after
// the previous one (50 cycles at 500 Hz; a longer gap is refused by the same
// rule, as an "invalid" line) and an input stops being fed past 200 cycles,
// so that the campaign tries inputs rather than cycles. The 60 s limit itself
// is what teleop_replay_test checks.
constexpr double kMaxGap = 0.1;
constexpr std::size_t kMaxCycles = 200;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::size_t outputs = 0;
  lapsurgie::tools::ReplaySession session(lapsurgie::teleop::default_config(), [&outputs](const std::string& out) {
    lapsurgie::fuzz::check(out.find('\n') == std::string::npos, "an output line spans lines");
    // Parsing every cycle's line would dominate the run: the first ones and every invalid one.
    if (++outputs <= kParsedOutputs || out.find("invalid") != std::string::npos) {
      lapsurgie::fuzz::check(nlohmann::json::parse(out, nullptr, false).is_object(), "an output line is not JSON");
    }
  }, kMaxGap);
  auto text = lapsurgie::fuzz::as_text(data, size);
  while (!text.empty() && session.cycles() < kMaxCycles) {
    const auto end = text.find('\n');
    session.feed(text.substr(0, end));
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  session.finish();
  return 0;
}
