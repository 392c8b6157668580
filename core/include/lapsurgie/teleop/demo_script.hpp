#pragma once
// The embedded demo's master motion (lapsurgie-console --demo): the paper's
// peg-transfer protocol (demo_protocol.hpp, docs/study.md "The demo's
// protocol") played on both master hands as master-script lines (the
// lapsurgie-replay format of interfaces.md) for the scripted master. The
// protocol's tip waypoints become hand motion through the same mapping the
// console applies (tip increment = scale · base_R_cam · view increment of
// the hand, view = view_R_master · master); a stroke that would leave the
// master's reach is clutched around (the pedal clutches both arms). The
// cycle ends where it starts, in master and in tip space, so it repeats.

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "lapsurgie/teleop/config.hpp"
#include "lapsurgie/teleop/demo_protocol.hpp"

namespace lapsurgie::teleop {

/// Half the stroke a demo hand makes from its start along each view axis
/// (m of master): about what a seated surgeon reaches on a dVRK master
/// without stretching; a move that would leave it is clutched around.
inline constexpr double kDemoMasterReach = 0.12;

/// Each pass starts with the hands resting at their starts this long (s):
/// the console engages the demo's arms once its RCM calibration is done,
/// and the relative mapping anchors wherever the hands are then, so that
/// must be before the protocol's first motion (docs/study.md "The demo's protocol").
inline constexpr double kDemoLeadIn = 8.0;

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
/// staircase the speed limiter clamps. The tip travel is fixed in metres by
/// the layout, so the master travel follows the configured scale.
DemoScript make_demo_script(const TeleopConfig& config, const PegTransferLayout& layout,
                            double line_rate_hz = 500.0);
/// The same on the shipped trainer box (default_peg_transfer_layout()).
DemoScript make_demo_script(const TeleopConfig& config, double line_rate_hz = 500.0);

}  // namespace lapsurgie::teleop
