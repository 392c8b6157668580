#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::teleop {

std::optional<Arm> arm_from_string(std::string_view name) {
  if (name == "left") return Arm::left;
  if (name == "right") return Arm::right;
  return std::nullopt;
}

}  // namespace lapsurgie::teleop
