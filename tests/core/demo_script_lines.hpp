#pragma once
// Plays one master-script line into a TeleopCycle as the scripted master
// does (pedals, hand poses, grippers, engage requests): shared by the demo
// script's tests.

#include <array>

#include "lapsurgie/teleop/master_script.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"

namespace lapsurgie::teleop {

inline void apply_script_line(const MasterScriptLine& line, Pedals& pedals,
                              std::array<MasterSample, 2>& hands, TeleopCycle& cycle) {
  if (line.operator_present) pedals.operator_present = *line.operator_present;
  if (line.clutch) pedals.clutch = *line.clutch;
  cycle.set_pedals(pedals);
  if (line.arm && line.pose) hands[index_of(*line.arm)].master_T_m = *line.pose;
  if (line.arm && line.gripper) hands[index_of(*line.arm)].gripper = *line.gripper;
  if (line.arm && line.engage) cycle.request_engage(*line.arm, *line.engage);
}

}  // namespace lapsurgie::teleop
