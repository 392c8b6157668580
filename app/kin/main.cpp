// lapsurgie-kin: the instrument model (interfaces.md) and the Unitree G1's arm
// kinematics (docs/g1.md) on JSON Lines.
#include <iostream>
#include <optional>
#include <string>
#include <string_view>

#include "lapsurgie/build_info.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"
#include "lapsurgie/tools/g1_kin_protocol.hpp"
#include "lapsurgie/tools/kin_protocol.hpp"

namespace {

constexpr std::string_view kUsage =
    "usage: lapsurgie-kin fk|ik [--profile FILE] [--time]\n"
    "       lapsurgie-kin g1 fk|ik [--urdf FILE] [--time]\n"
    "  fk  stdin lines {\"rcm\":[x,y,z], \"handle\":POSE} or {\"rcm\":.., \"ee\":POSE}\n"
    "  ik  stdin lines {\"rcm\":[x,y,z], \"tip\":POSE, \"seed\":POSE?}  (seed: a handle pose)\n"
    "  POSE = {\"p\":[x,y,z], \"q\":[x,y,z,w]}, SI units; one output line per input line.\n"
    "  --profile FILE  instrument profile (default: the shipped ArtiSential profile)\n"
    "  g1 fk  stdin lines {\"arm\":\"left|right\", \"q\":[7], \"waist\":[3]?}  (rad)\n"
    "  g1 ik  stdin lines {\"arm\":.., \"target\":POSE, \"seed\":[7]?, \"waist\":[3]?, \"dt\":s?}\n"
    "         the G1's arms (docs/g1.md): POSE = pelvis_T_wrist; seed = the last q (default 0);\n"
    "         without dt no speed limit applies (dt = infinity)\n"
    "  --urdf FILE     G1 URDF (default: the shipped g1_29dof_rev_1_0.urdf)\n"
    "  --time          add \"solve_ns\", the wall time of each solve (ik)\n"
    "  --version       print versions and exit\n";

struct Options {
  bool g1 = false;  ///< the G1's arms instead of the instrument
  lapsurgie::tools::KinMode mode = lapsurgie::tools::KinMode::forward;
  std::optional<std::string> profile_file;
  std::optional<std::string> urdf_file;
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
    } else if (arg == "--urdf" && i + 1 < argc) {
      options.urdf_file = argv[++i];
    } else if (arg == "g1" && !have_mode && !options.g1) {
      options.g1 = true;
    } else if ((arg == "fk" || arg == "ik") && !have_mode) {
      options.mode = arg == "fk" ? lapsurgie::tools::KinMode::forward : lapsurgie::tools::KinMode::inverse;
      have_mode = true;
    } else {
      std::cerr << "lapsurgie-kin: unexpected argument '" << arg << "'\n" << kUsage;
      exit_code = 2;
      return std::nullopt;
    }
  }
  const char* problem = !have_mode                           ? "say fk or ik"
                        : options.g1 && options.profile_file ? "--profile is not for g1"
                        : !options.g1 && options.urdf_file   ? "--urdf is only for g1"
                                                             : nullptr;
  if (problem != nullptr) {
    std::cerr << "lapsurgie-kin: " << problem << "\n" << kUsage;
    exit_code = 2;
    return std::nullopt;
  }
  return options;
}

// Flushed per line so a driving process can work line by line.
template <typename Processor>
int process_lines(const Processor& processor) {
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) std::cout << processor.process(line) << std::endl;
  return 0;
}

int run_g1(const Options& options) {
  const auto mode = options.mode == lapsurgie::tools::KinMode::forward ? lapsurgie::tools::G1KinMode::forward
                                                                       : lapsurgie::tools::G1KinMode::inverse;
  if (!options.urdf_file) {
    return process_lines(lapsurgie::tools::G1KinLineProcessor(mode, lapsurgie::robot::G1Model::shipped(),
                                                              options.time_solves));
  }
  const auto model = lapsurgie::robot::G1Model::load(*options.urdf_file);
  if (!model) {
    std::cerr << "lapsurgie-kin: " << model.error().message << "\n";
    return 1;
  }
  return process_lines(lapsurgie::tools::G1KinLineProcessor(mode, model.value(), options.time_solves));
}

}  // namespace

int main(int argc, char** argv) {
  int exit_code = 0;
  const auto options = parse_arguments(argc, argv, exit_code);
  if (!options) return exit_code;
  if (options->g1) return run_g1(*options);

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

  return process_lines(lapsurgie::tools::KinLineProcessor(options->mode, profile, options->time_solves));
}
