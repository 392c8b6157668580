// lapsurgie-calib: the calibration wizards' work from image folders and pose
// files, for technicians and automated checks (usage: arguments.cpp).
#include <iostream>

#include "arguments.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace lapsurgie::calib_cli;
  const auto arguments = parse_arguments(argc, argv);
  if (!arguments) {
    std::cerr << "lapsurgie-calib: " << arguments.error().message << "\n" << kUsage;
    return kExitBadInput;
  }
  if (arguments->command == "help") {
    std::cout << kUsage;
    return 0;
  }
  if (arguments->command == "intrinsics") return run_intrinsics(*arguments);
  if (arguments->command == "rcm") return run_rcm(*arguments);
  return run_registration(*arguments);
}
