#pragma once
// A servo_cp as the console sends it, in the robot base frame: shared by the
// tests that command the simulator directly.

#include <Eigen/Geometry>

#include "lapsurgie/sim/commands.hpp"

namespace lapsurgie::test {

inline sim::ServoCpCommand servo_command(const Eigen::Isometry3d& base_T_ee, double t) {
  sim::ServoCpCommand command;
  command.t = t;
  command.frame_id = "base";
  command.base_p_ee = base_T_ee.translation();
  command.q_xyzw = Eigen::Quaterniond(base_T_ee.linear()).coeffs();  // x, y, z, w
  return command;
}

}  // namespace lapsurgie::test
