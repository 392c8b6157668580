#include "lapsurgie/teleop/demo_protocol.hpp"

#include <algorithm>
#include <utility>

namespace lapsurgie::teleop {
namespace {

constexpr int kFrontLeft = 0, kFrontRight = 1, kBackLeft = 2, kBackRight = 3;

/// Appends phases, keeping where the tips and grippers are.
class PhaseWriter {
 public:
  PhaseWriter(const std::array<Eigen::Vector3d, 2>& tips, const DemoPace& pace) : pace_(pace) {
    now_.tip = tips;
    now_.gripper = {kDemoGripperClosed, kDemoGripperClosed};
  }

  /// Both tips to their targets, timed by the one that goes furthest.
  void move(std::string what, const std::array<Eigen::Vector3d, 2>& tip, bool carrying) {
    double distance = 0.0;
    for (int i = 0; i < 2; ++i) distance = std::max(distance, (tip[i] - now_.tip[i]).norm());
    // Minimum jerk peaks at 1.875 × the mean speed.
    const double speed = carrying ? pace_.carry_speed : pace_.free_speed;
    DemoPhase phase = now_;
    phase.what = std::move(what);
    phase.tip = tip;
    phase.duration = std::max(pace_.min_move, 1.875 * distance / speed);
    push(phase);
  }
  void move(std::string what, Arm arm, const Eigen::Vector3d& tip, bool carrying) {
    std::array<Eigen::Vector3d, 2> both = now_.tip;
    both[index_of(arm)] = tip;
    move(std::move(what), both, carrying);
  }
  void jaw(std::string what, Arm arm, double gripper) {
    DemoPhase phase = now_;
    phase.what = std::move(what);
    phase.gripper[index_of(arm)] = gripper;
    phase.duration = pace_.jaw_time;
    push(phase);
  }
  /// The next move also takes the arm's gripper there (opening on the way).
  void set_gripper_during_next_move(Arm arm, double gripper) { now_.gripper[index_of(arm)] = gripper; }

  std::vector<DemoPhase> phases;

 private:
  void push(const DemoPhase& phase) {
    phases.push_back(phase);
    now_ = phase;
  }
  DemoPace pace_;
  DemoPhase now_;
};

Eigen::Vector3d at(const Eigen::Vector2d& xy, double z) { return {xy.x(), xy.y(), z}; }

Arm other(Arm arm) { return arm == Arm::left ? Arm::right : Arm::left; }

/// +1 for the left arm (base +y), −1 for the right.
double side(Arm arm) { return arm == Arm::left ? 1.0 : -1.0; }

/// One ring from peg `from` (the giver's side) to peg `to` (the taker's).
void transfer(PhaseWriter& out, const PegTransferLayout& layout, Arm giver, int from, int to,
              const std::string& name) {
  const Arm taker = other(giver);
  const double r = layout.rim_radius;
  const double carry_z = layout.peg_top_z + layout.lift_clearance + layout.ring_half_thickness;
  const Eigen::Vector2d source = layout.peg_xy[from];
  const Eigen::Vector2d target = layout.peg_xy[to];
  const Eigen::Vector2d middle(0.5 * (source.x() + target.x()), layout.handoff_y);
  // Each arm holds the rim on its own side: the giver's +y (left) or −y.
  const Eigen::Vector2d giver_rim(0.0, side(giver) * r);
  const Eigen::Vector2d taker_rim(0.0, side(taker) * r);
  const Eigen::Vector2d giver_clear(0.0, side(giver) * (r + layout.standoff));
  const Eigen::Vector2d taker_clear(0.0, side(taker) * (r + layout.standoff));
  const Eigen::Vector3d grasp = at(source + giver_rim, layout.ring_rest_z[from]);

  const std::string g(to_string(giver)), k(to_string(taker));
  // The taker waits beside the middle at carry height, its jaw open.
  std::array<Eigen::Vector3d, 2> tips;
  tips[index_of(giver)] = grasp + Eigen::Vector3d(0, 0, layout.approach_height);
  tips[index_of(taker)] = at(middle + taker_clear, carry_z);
  out.set_gripper_during_next_move(giver, kDemoGripperOpen);
  out.move(name + ": " + g + " over the ring's " + g + " rim, " + k + " beside the middle", tips, false);
  out.jaw(name + ": " + k + " opens", taker, kDemoGripperOpen);
  out.move(name + ": " + g + " down to the rim", giver, grasp, false);
  out.jaw(name + ": " + g + " grasps", giver, kDemoGripperClosed);
  out.move(name + ": " + g + " lifts it straight off the peg", giver, at(source + giver_rim, carry_z), true);
  out.move(name + ": " + g + " carries it to the middle", giver, at(middle + giver_rim, carry_z), true);
  out.move(name + ": " + k + " reaches the opposite rim", taker, at(middle + taker_rim, carry_z), false);
  out.jaw(name + ": " + k + " grasps", taker, kDemoGripperClosed);
  out.jaw(name + ": " + g + " lets go (hand-off)", giver, kDemoGripperOpen);
  out.move(name + ": " + g + " backs away", giver, at(middle + giver_clear, carry_z), false);
  out.jaw(name + ": " + g + " closes, clear of the ring", giver, kDemoGripperClosed);
  out.move(name + ": " + k + " carries it over the peg", taker, at(target + taker_rim, carry_z), true);
  out.jaw(name + ": " + k + " releases it onto the peg", taker, kDemoGripperOpen);
  out.move(name + ": " + k + " rises clear", taker, at(target + taker_rim, carry_z + layout.approach_height), false);
  out.jaw(name + ": " + k + " closes", taker, kDemoGripperClosed);
}

}  // namespace

PegTransferLayout default_peg_transfer_layout() {
  PegTransferLayout layout;
  layout.peg_xy = {Eigen::Vector2d(0.33, 0.02), Eigen::Vector2d(0.33, -0.02), Eigen::Vector2d(0.37, 0.02),
                   Eigen::Vector2d(0.37, -0.02)};
  layout.peg_top_z = -0.26;
  layout.ring_rest_z = {-0.293, -0.293, -0.293, -0.293};  // on the straw at every peg
  return layout;
}

std::vector<DemoPhase> peg_transfer_phases(const PegTransferLayout& layout,
                                           const std::array<Eigen::Vector3d, 2>& neutral_tips,
                                           const DemoPace& pace) {
  PhaseWriter out(neutral_tips, pace);
  transfer(out, layout, Arm::left, kFrontLeft, kFrontRight, "front ring, left to right");
  transfer(out, layout, Arm::left, kBackLeft, kBackRight, "back ring, left to right");
  transfer(out, layout, Arm::right, kFrontRight, kFrontLeft, "front ring, right to left");
  transfer(out, layout, Arm::right, kBackRight, kBackLeft, "back ring, right to left");
  out.move("both tips back to neutral", neutral_tips, false);
  return std::move(out.phases);
}

}  // namespace lapsurgie::teleop
