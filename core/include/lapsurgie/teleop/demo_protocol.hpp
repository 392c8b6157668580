#pragma once
// The paper's peg-transfer protocol as tool-tip waypoints (docs/study.md
// "The demo's protocol"): the giving arm lifts a ring off its peg by the rim
// nearest it, carries it to the middle, the other arm takes the opposite
// rim, the giver lets go (hand-off) and the taker drops it onto the peg of
// its side; front row first, then the back row; then the same back from
// right to left, so the cycle ends where it starts. Base frame, SI; the
// master-script writer (demo_script.hpp) turns the phases into master
// motion with clutching. No simulator here: the layout is plain data and a
// test checks it against the shipped trainer box.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::teleop {

/// The trainer box as far as the protocol needs it. Pegs by index as in
/// trainer-box.json: 0 front-left, 1 front-right, 2 back-left, 3 back-right.
struct PegTransferLayout {
  std::array<Eigen::Vector2d, 4> peg_xy{};  ///< peg axes, m
  double peg_top_z = 0.0;                   ///< m
  std::array<double, 4> ring_rest_z{};      ///< ring centre z lying at each peg, m
  double rim_radius = 0.008;                ///< rim centreline, (ID + OD) / 4, m
  double ring_half_thickness = 0.002;       ///< m
  double lift_clearance = 0.012;            ///< ring bottom above the peg top while carried, m
  double approach_height = 0.015;           ///< tip above its grasp point before the descent, m
  double standoff = 0.017;                  ///< tip from its rim point before and after a hand-off, m
  double handoff_y = 0.0;                   ///< ring centre y at the hand-off ("the middle"), m
};

/// The shipped trainer box's layout (resources/trainer/trainer-box.json).
PegTransferLayout default_peg_transfer_layout();

/// Gripper openings of the master (rad; the shipped grasper maps them 1:1 to jaw radians).
inline constexpr double kDemoGripperClosed = 0.0;
inline constexpr double kDemoGripperOpen = 0.70;  ///< 40°: well past the grasp's 20°

/// One stretch of the protocol: both tips move (minimum jerk) from where
/// the previous phase left them to `tip` while the grippers go to `gripper`.
struct DemoPhase {
  std::string what;                      ///< one line a person reads
  double duration = 0.0;                 ///< s
  std::array<Eigen::Vector3d, 2> tip{};  ///< base_p_tt at the end, by index_of(arm)
  std::array<double, 2> gripper{};       ///< master gripper at the end, rad
};

/// Speeds the phases are timed with (peak of the minimum-jerk profile).
struct DemoPace {
  /// Well under the console's 0.15 m/s: a loop cycle that takes several
  /// script lines at once (a late cycle on a loaded machine) sees a multiple.
  double free_speed = 0.04;    ///< m/s, an empty tip
  double carry_speed = 0.025;  ///< m/s, a tip holding a ring
  double jaw_time = 1.4;      ///< s: 40° even at the slow 36°/s after a clutch
  double min_move = 0.6;      ///< s
};

/// One full cycle from and back to the neutral tips, with the grippers closed at both ends.
std::vector<DemoPhase> peg_transfer_phases(const PegTransferLayout& layout,
                                           const std::array<Eigen::Vector3d, 2>& neutral_tips,
                                           const DemoPace& pace = {});

}  // namespace lapsurgie::teleop
