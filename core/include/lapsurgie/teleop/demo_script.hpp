#pragma once
// The embedded demo's master motion (lapsurgie-console --demo): a bimanual,
// peg-transfer-like cycle with clutching, written as master-script lines
// (the lapsurgie-replay format of interfaces.md) for the scripted master.
// Both tips reach over the first peg row, plunge, grasp, lift, carry the
// ring across with a wrist roll, clutch to re-centre the hands, carry on to
// the second row, release, clutch again and come back. The cycle ends where
// it starts, in master and in tip space, so it repeats without a jump.
// Motions are written in the view frame (what the surgeon sees) and turned
// into master poses with the configuration's view_R_master and scale.

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "lapsurgie/teleop/config.hpp"

namespace lapsurgie::teleop {

struct DemoScript {
  std::vector<std::string> lines;  ///< JSON Lines, times from 0
  double period = 0.0;             ///< s: repeat after this long
};

/// Where the demo's hands start (by index_of(arm)): a shoulder width apart
/// in the view, 100 mm left and right of the centre, palms as the master's
/// base frame. The interactive master starts its hands there too.
std::array<Eigen::Isometry3d, 2> demo_hand_start(const TeleopConfig& config);

/// Lines at `line_rate_hz` during motions (the scripted master streams the
/// current pose in between). Dense enough that no loop cycle (up to 1 kHz)
/// sees a step faster than the tip speed limit: a sparse script is a
/// staircase the speed limiter clamps. The tip travel is fixed in millimetres, so the
/// master travel follows the configured scale.
DemoScript make_demo_script(const TeleopConfig& config, double line_rate_hz = 500.0);

}  // namespace lapsurgie::teleop
