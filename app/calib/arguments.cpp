#include "arguments.hpp"

#include <set>
#include <vector>

namespace lapsurgie::calib_cli {
namespace {

struct CommandOptions {
  const char* command;
  std::vector<std::string> required;
  std::vector<std::string> optional;
};

const std::vector<CommandOptions>& commands() {
  static const std::vector<CommandOptions> table = {
      {"intrinsics", {"camera", "images", "out"}, {"board"}},
      {"rcm", {"images", "intrinsics", "camera-pose", "out"}, {"board"}},
      {"registration", {"images", "poses", "intrinsics", "out"}, {"target"}},
  };
  return table;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  for (const std::string& known : names) {
    if (known == name) return true;
  }
  return false;
}

}  // namespace

const std::string_view kUsage =
    "usage:\n"
    "  lapsurgie-calib intrinsics --camera NAME --images DIR [--board FILE|shipped] --out FILE\n"
    "  lapsurgie-calib rcm --images DIR --intrinsics FILE --camera-pose FILE\n"
    "                      [--board FILE|shipped] --out FILE\n"
    "  lapsurgie-calib registration --images DIR --poses FILE.jsonl --intrinsics FILE\n"
    "                      [--target FILE|shipped] --out FILE\n"
    "Runs a calibration on the images of DIR (png, jpg, pgm; in name order), prints one\n"
    "JSON line per image {\"image\", \"verdict\", \"reason\"?, \"markers\", \"corners\"} and a\n"
    "summary line {\"summary\": KIND, \"status\", ...}, and writes --out atomically.\n"
    "  --board / --target  board definition (resources/calibration/README.md), default shipped\n"
    "  --intrinsics        an intrinsics calibration file or a simulator stereo camera file\n"
    "  --camera-pose       {\"base_T_cam\": {\"p\": [m], \"q\": [x, y, z, w]}}\n"
    "  --poses             JSON lines {\"image\": NAME, \"base_T_gripper\": {\"p\", \"q\"}}\n"
    "exit: 0 written, 1 bad arguments or input files, 2 calibration refused, 3 --out not written\n";

std::string Arguments::value_or(const std::string& name, const std::string& fallback) const {
  const auto found = values.find(name);
  return found == values.end() ? fallback : found->second;
}

Expected<Arguments> parse_arguments(int argc, const char* const* argv) {
  Arguments out;
  if (argc < 2) return Error{"no command given"};
  out.command = argv[1];
  if (out.command == "--help" || out.command == "-h" || out.command == "help") {
    out.command = "help";
    return out;
  }
  const CommandOptions* command = nullptr;
  for (const CommandOptions& known : commands()) {
    if (out.command == known.command) command = &known;
  }
  if (command == nullptr) {
    return Error{"unknown command '" + out.command + "' (intrinsics, rcm or registration)"};
  }
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) return Error{"unexpected argument '" + arg + "'"};
    const std::string name = arg.substr(2);
    if (!contains(command->required, name) && !contains(command->optional, name)) {
      return Error{out.command + ": unknown option '" + arg + "'"};
    }
    if (i + 1 >= argc || std::string_view(argv[i + 1]).empty()) {
      return Error{out.command + ": option '" + arg + "' needs a value"};
    }
    if (!out.values.emplace(name, argv[++i]).second) {
      return Error{out.command + ": option '" + arg + "' given twice"};
    }
  }
  for (const std::string& name : command->required) {
    if (out.values.count(name) == 0) return Error{out.command + ": missing --" + name};
  }
  return out;
}

}  // namespace lapsurgie::calib_cli
