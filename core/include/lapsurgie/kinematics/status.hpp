#pragma once

#include <string_view>

#include "lapsurgie/common/bounded_text.hpp"

namespace lapsurgie::kinematics {

/// Why a map failed or what bound: fixed capacity, so that the loop's
/// solves never allocate (docs/teleop.md "The loop thread").
using StatusText = BoundedText<256>;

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
