#pragma once
// The three calibrations of lapsurgie-calib on a folder of images; each
// returns the process exit code (arguments.cpp's usage lists them).

#include "arguments.hpp"

namespace lapsurgie::calib_cli {

inline constexpr int kExitWritten = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitRefused = 2;
inline constexpr int kExitNotWritten = 3;

int run_intrinsics(const Arguments& arguments);
int run_rcm(const Arguments& arguments);
int run_registration(const Arguments& arguments);

}  // namespace lapsurgie::calib_cli
