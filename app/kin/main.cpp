// lapsurgie-kin: the instrument model on JSON Lines (interfaces.md).
#include <iostream>
#include <optional>
#include <string>
#include <string_view>

#include "lapsurgie/build_info.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/tools/kin_protocol.hpp"

namespace {

constexpr std::string_view kUsage =
    "usage: lapsurgie-kin fk|ik [--profile FILE] [--time]\n"
    "  fk  stdin lines {\"rcm\":[x,y,z], \"handle\":POSE} or {\"rcm\":.., \"ee\":POSE}\n"
    "  ik  stdin lines {\"rcm\":[x,y,z], \"tip\":POSE, \"seed\":POSE?}  (seed: a handle pose)\n"
    "  POSE = {\"p\":[x,y,z], \"q\":[x,y,z,w]}, SI units; one output line per input line.\n"
    "  --profile FILE  instrument profile (default: the shipped ArtiSential profile)\n"
    "  --time          add \"solve_ns\", the wall time of each solve (ik)\n"
    "  --version       print versions and exit\n";

struct Options {
  lapsurgie::tools::KinMode mode = lapsurgie::tools::KinMode::forward;
  std::optional<std::string> profile_file;
  bool time_solves = false;
};

// Returns nothing after printing why, when the arguments are unusable.
std::optional<Options> parse_arguments(int argc, char** argv, int& exit_code) {
  Options options;
  bool have_mode = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      exit_code = 0;
      return std::nullopt;
    }
    if (arg == "--version") {
      std::cout << lapsurgie::describe(lapsurgie::core_build_info()) << "\n";
      exit_code = 0;
      return std::nullopt;
    }
    if (arg == "--time") {
      options.time_solves = true;
    } else if (arg == "--profile" && i + 1 < argc) {
      options.profile_file = argv[++i];
    } else if ((arg == "fk" || arg == "ik") && !have_mode) {
      options.mode = arg == "fk" ? lapsurgie::tools::KinMode::forward
                                 : lapsurgie::tools::KinMode::inverse;
      have_mode = true;
    } else {
      std::cerr << "lapsurgie-kin: unexpected argument '" << arg << "'\n" << kUsage;
      exit_code = 2;
      return std::nullopt;
    }
  }
  if (!have_mode) {
    std::cerr << "lapsurgie-kin: say fk or ik\n" << kUsage;
    exit_code = 2;
    return std::nullopt;
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  int exit_code = 0;
  const auto options = parse_arguments(argc, argv, exit_code);
  if (!options) return exit_code;

  lapsurgie::kinematics::InstrumentProfile profile;
  if (options->profile_file) {
    auto loaded = lapsurgie::kinematics::load_profile(*options->profile_file);
    if (!loaded) {
      std::cerr << "lapsurgie-kin: " << loaded.error().message << "\n";
      return 1;
    }
    profile = loaded.value();
  } else {
    profile = lapsurgie::kinematics::shipped_profile();
  }

  const lapsurgie::tools::KinLineProcessor processor(options->mode, profile, options->time_solves);
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) {
    // Flushed per line so a driving process can work line by line.
    std::cout << processor.process(line) << std::endl;
  }
  return 0;
}
