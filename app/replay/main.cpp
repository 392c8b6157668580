// lapsurgie-replay: the teleoperation core, offline, on a recorded master
// stream (interfaces.md). Reads JSON Lines events on stdin, writes one line
// per arm per cycle on stdout. With --bag DIR: a recording's cycles run
// again through the current core and compared (docs/recording.md "Replay").
#include <iostream>
#include <optional>
#include <string>
#include <string_view>

#include "bag_input.hpp"
#include "lapsurgie/devices/recording/recording_reader.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/tools/bag_replay.hpp"
#include "lapsurgie/tools/replay_session.hpp"

namespace {

constexpr std::string_view kUsage =
    "usage: lapsurgie-replay [--config FILE] < master.jsonl > cycles.jsonl\n"
    "       lapsurgie-replay --bag DIR [--config FILE] > report.json\n"
    "  input  {\"t\", \"arm\":\"left|right\", \"pose\":POSE?, \"gripper\"?, \"clutch\"?,\n"
    "          \"operator_present\"?, \"camera\"?, \"robot_link\"?, \"engage\"?, \"acknowledge\"?}\n"
    "  output {\"t\", \"arm\", \"state\", \"published\", \"tip\"?, \"ee\"?, \"jaw\"?, \"theta1\"?,\n"
    "          \"theta2\"?, \"ik_status\"?, \"events\":[..], \"event_messages\":[..]}\n"
    "  t      s from the start of the recording: finite, in [0, 1e6], not earlier than the\n"
    "         previous line and at most 60 s after it (a longer pause is a new recording)\n"
    "  a line that breaks a rule runs no cycle and answers {\"status\":\"invalid\", \"line\", \"error\"}\n"
    "  --config FILE  console configuration (default: the shipped one, matching lapsurgie-sim;\n"
    "                 with --bag: the recording's own, from its journal)\n"
    "  --bag DIR      replay a recording's loop cycles (the master stream, pedals and every\n"
    "                 other input the loop took) through this core and compare its commands;\n"
    "                 prints {\"cycles\", \"compared\", \"divergent_cycles\", \"first_divergence\",\n"
    "                 \"max_difference\", \"state_mismatches\", \"warnings\"}; exit 0 no divergence,\n"
    "                 1 divergence, 2 bad arguments or an unreadable recording\n";
static_assert(lapsurgie::tools::kMaxReplayTime == 1e6 && lapsurgie::tools::kMaxReplayGap == 60.0,
              "the usage text states these bounds");

/// --bag DIR: the replay of a recording; the exit status says whether it diverged.
int replay_bag(const std::string& directory, const std::string& config_file) {
  std::optional<lapsurgie::teleop::TeleopConfig> config_override;
  if (!config_file.empty()) {
    auto loaded = lapsurgie::teleop::load_config(config_file);
    if (!loaded) {
      std::cerr << "lapsurgie-replay: " << loaded.error().message << "\n";
      return 2;
    }
    config_override = loaded.value();
  }
  const auto recording = lapsurgie::devices::recording::read_recording(directory);
  if (!recording) {
    std::cerr << "lapsurgie-replay: " << recording.error().message << "\n";
    return 2;
  }
  const auto input = lapsurgie::app::bag_replay_input(recording.value(), config_override);
  if (!input) {
    std::cerr << "lapsurgie-replay: " << input.error().message << "\n";
    return 2;
  }
  const lapsurgie::tools::BagReplayReport report = lapsurgie::tools::replay_bag(input.value());
  std::cout << lapsurgie::tools::to_json(report).dump(2) << "\n";
  return report.diverged() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_file;
  std::optional<std::string> bag;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (arg == "--config" && i + 1 < argc) {
      config_file = argv[++i];
    } else if (arg == "--bag" && i + 1 < argc) {
      bag = argv[++i];
    } else {
      std::cerr << "lapsurgie-replay: unexpected argument '" << arg << "'\n" << kUsage;
      return 2;
    }
  }

  if (bag) return replay_bag(*bag, config_file);

  lapsurgie::teleop::TeleopConfig config = lapsurgie::teleop::default_config();
  if (!config_file.empty()) {
    auto loaded = lapsurgie::teleop::load_config(config_file);
    if (!loaded) {
      std::cerr << "lapsurgie-replay: " << loaded.error().message << "\n";
      return 1;
    }
    config = loaded.value();
  }

  std::ios::sync_with_stdio(false);
  lapsurgie::tools::ReplaySession session(config, [](const std::string& line) {
    std::cout << line << '\n';
  });
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines carry no event
    session.feed(line);
  }
  session.finish();
  std::cout.flush();
  return 0;
}
