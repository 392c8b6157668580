#pragma once

#include <string_view>

namespace lapsurgie::kinematics {

/// Outcome of a kinematic map, as reported by every solve (kinematics.md).
enum class Status {
  ok,           ///< exact, inside the limits
  limited,      ///< a limit binds: the soft-limit least-squares answer
  unreachable,  ///< no valid chain: tip outside the port, too deep, or l0 cos θ1 ≤ l12
  invalid,      ///< bad input: non-finite, non-unit quaternion, tip at the port, bad profile
};

constexpr std::string_view to_string(Status status) {
  switch (status) {
    case Status::ok: return "ok";
    case Status::limited: return "limited";
    case Status::unreachable: return "unreachable";
    case Status::invalid: return "invalid";
  }
  return "invalid";
}

}  // namespace lapsurgie::kinematics
