#pragma once
// Numbers in the bridge's messages for people (fixed decimals), private to core/src/robot.

#include <sstream>
#include <string>

#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::robot::detail {

inline std::string fixed(double value, int decimals) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << value;
  return out.str();
}

inline std::string side_name(teleop::Arm arm) { return std::string(teleop::to_string(arm)); }

}  // namespace lapsurgie::robot::detail
