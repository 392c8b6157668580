#include "lapsurgie/sim/commands.hpp"

#include <cmath>
#include <sstream>

#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/math/validation.hpp"

namespace lapsurgie::sim {

Expected<Eigen::Isometry3d> validate_servo_cp(const ServoCpCommand& command, const std::string& base_frame) {
  if (command.frame_id != base_frame) {
    return Error{"servo_cp in frame \"" + command.frame_id + "\", not \"" + base_frame + "\""};
  }
  return math::make_pose(command.base_p_ee, command.q_xyzw);
}

std::optional<std::string> jaw_problem(double jaw, double jaw_max) {
  if (!std::isfinite(jaw)) return "jaw opening is not finite";
  if (jaw >= -kJawTolerance && jaw <= jaw_max + kJawTolerance) return std::nullopt;
  std::ostringstream message;
  message << "jaw opening " << jaw << " rad (" << math::rad_to_deg(jaw)
          << " deg) is outside [0, " << jaw_max << "] rad (0 to " << math::rad_to_deg(jaw_max)
          << " deg)";
  return message.str();
}

}  // namespace lapsurgie::sim
