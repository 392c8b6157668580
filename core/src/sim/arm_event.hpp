#pragma once
// An event of one simulated arm (private to core/src/sim).

#include <string>
#include <utility>

#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::sim::detail {

inline teleop::Event arm_event(double t, teleop::Arm arm, const char* name, std::string message) {
  teleop::Event event;
  event.t = t;
  event.arm = arm;
  event.name = name;
  event.message = std::move(message);
  return event;
}

}  // namespace lapsurgie::sim::detail
