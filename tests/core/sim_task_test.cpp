// The simulated peg-transfer task (docs/study.md, "The simulated task"):
// scripted tool-tip motions through PegTransferTask that produce each event
// kind and each of the paper's six error types, and the paper's protocol
// done cleanly without a single error.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lapsurgie/sim/peg_transfer_geometry.hpp"
#include "lapsurgie/sim/peg_transfer_task.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "sim_task_fixtures.hpp"

namespace lapsurgie::sim {
namespace {

using Eigen::Vector3d;
using study::ErrorType;
using teleop::Arm;
using test::describe;
using test::errors_in;
using test::TaskScript;

using Lines = std::vector<std::string>;

// The shipped box: pegs 0 front-left (0.33, 0.02), 1 front-right (0.33,
// −0.02), 2 back-left (0.37, 0.02), 3 back-right (0.37, −0.02), floor
// −0.30 m; ring 0 on peg 0, ring 1 on peg 2, both lying on straws at
// z = −0.293 m (centre); straw s lies 8 mm behind peg s's axis.
const TrainerBox& box() { return shipped_trainer_box(); }

constexpr double kRim = 0.008;     // rim centreline radius of the shipped rings
constexpr double kCarry = -0.24;   // tip height while carrying: ring 20 mm above the pegs

// The near side of a ring's rim (towards the robot): where the left tool grasps.
Vector3d near_rim(int ring) { return box().rings[static_cast<std::size_t>(ring)].base_p_center - Vector3d(kRim, 0, 0); }

// Opens the jaw above `rim`, goes down to it and closes on it.
void grasp_at(TaskScript& script, Arm arm, const Vector3d& rim) {
  script.jaw(arm, 40.0);
  script.move(arm, Vector3d(rim.x(), rim.y(), -0.27));
  script.move(arm, rim);
  script.jaw(arm, 0.0);
}

// Left grasps `ring` on its peg, lifts it, carries it to y = 0 (between
// the pegs), the right tool grasps its far side, the left lets go and goes
// away, the right carries it over peg `to` and lets go there.
void transfer(TaskScript& script, int ring, int to) {
  const Vector3d rim = near_rim(ring);
  grasp_at(script, Arm::left, rim);
  script.move(Arm::left, Vector3d(rim.x(), rim.y(), kCarry));
  script.move(Arm::left, Vector3d(rim.x(), 0.0, kCarry));
  script.jaw(Arm::right, 40.0);
  script.move(Arm::right, Vector3d(rim.x() + 2 * kRim, 0.0, kCarry));
  script.jaw(Arm::right, 0.0);
  script.jaw(Arm::left, 40.0);
  script.move(Arm::left, Vector3d(0.35, 0.045, -0.22));
  const Vector3d& peg = box().pegs[static_cast<std::size_t>(to)].base_p_foot;
  script.move(Arm::right, Vector3d(peg.x() + kRim, peg.y(), kCarry));
  script.jaw(Arm::right, 40.0);
  script.move(Arm::right, Vector3d(0.35, -0.045, -0.22));
}

TEST(SimTask, TheShippedBoxStartsBothRingsOnTheLeftPegsOnStraws) {
  const PegTransferTask task(box());
  ASSERT_EQ(task.ring_count(), 2u);
  ASSERT_EQ(task.straw_count(), 4u);
  EXPECT_EQ(task.peg_of(0), 0) << "front-left";
  EXPECT_EQ(task.peg_of(1), 2) << "back-left";
  for (int s = 0; s < 4; ++s) {
    const Straw& straw = box().straws[static_cast<std::size_t>(s)];
    EXPECT_NEAR(straw.base_p_center.z(), box().floor_z() + 0.5 * straw.diameter, 1e-12);
    // The ring lies flat on the straw: its underside on the straw's top.
    if (s == 0 || s == 2) {
      const Ring& ring = box().rings[static_cast<std::size_t>(s / 2)];
      EXPECT_NEAR(ring.base_p_center.z() - 0.5 * ring.thickness, box().floor_z() + straw.diameter, 1e-12);
    }
  }
  for (int r = 0; r < 2; ++r) EXPECT_FALSE(task.holder(r));
}

TEST(SimTask, TheProtocolDoneCleanlyGivesEveryStepAndNoError) {
  TaskScript script(box());
  transfer(script, 0, 1);
  EXPECT_EQ(describe(script.take()),
            (Lines{"touch(left, ring 0, peg 0)", "grasp(left, ring 0, peg 0)", "grasp(right, ring 0, peg -1)",
                   "release(left, ring 0, peg -1)", "handoff(right, ring 0, peg -1)",
                   "release(right, ring 0, peg -1)", "placed(right, ring 0, peg 1)"}));
  const Ring& ring = box().rings[0];
  EXPECT_TRUE(script.ring_center(0).isApprox(Vector3d(0.33, -0.02, ring.base_p_center.z()), 1e-9))
      << "on the front-right peg, lying on its straw: " << script.ring_center(0).transpose();
  EXPECT_EQ(script.task().peg_of(0), 1);
  transfer(script, 1, 3);
  EXPECT_EQ(describe(script.take()),
            (Lines{"touch(left, ring 1, peg 2)", "grasp(left, ring 1, peg 2)", "grasp(right, ring 1, peg -1)",
                   "release(left, ring 1, peg -1)", "handoff(right, ring 1, peg -1)",
                   "release(right, ring 1, peg -1)", "placed(right, ring 1, peg 3)"}));
  EXPECT_EQ(script.task().peg_of(1), 3);
  // Closing in free space, far from every ring, is nothing.
  script.jaw(Arm::left, 0.0);
  script.jaw(Arm::right, 0.0);
  EXPECT_EQ(describe(script.take()), Lines{});
}

TEST(SimTask, AGraspedRingFollowsTheTipRigidly) {
  TaskScript script(box());
  grasp_at(script, Arm::left, near_rim(0));
  EXPECT_EQ(script.task().holder(0), Arm::left);
  EXPECT_TRUE(script.task().held_by(0, Arm::left));
  const Vector3d offset = script.ring_center(0) - script.tip(Arm::left);
  script.move(Arm::left, Vector3d(0.30, 0.05, -0.22));
  EXPECT_TRUE((script.ring_center(0) - script.tip(Arm::left)).isApprox(offset, 1e-12));
  EXPECT_LT((script.ring_center(0) - Vector3d(0.308, 0.05, -0.22)).norm(), 1e-9);
}

TEST(SimTask, ClosingNearARingButOutsideTheCaptureToleranceIsAFailedPickUp) {
  TaskScript script(box());
  grasp_at(script, Arm::left, near_rim(0) - Vector3d(0.006, 0, 0));  // 6 mm short of the rim
  const std::vector<TaskEvent> missed = script.take();
  ASSERT_EQ(describe(missed), (Lines{"error:failed_pickup(left, ring 0, peg 0)"}));
  EXPECT_NE(missed[0].detail.find("6.0 mm"), std::string::npos) << missed[0].detail;
  EXPECT_FALSE(script.task().holder(0));
  // Then the pick-up done right.
  script.jaw(Arm::left, 40.0);
  script.move(Arm::left, near_rim(0));
  script.jaw(Arm::left, 0.0);
  EXPECT_EQ(describe(script.take()), (Lines{"touch(left, ring 0, peg 0)", "grasp(left, ring 0, peg 0)"}));
  // Closing 12 mm from every rim is no attempt at all.
  TaskScript far(box());
  grasp_at(far, Arm::left, near_rim(0) - Vector3d(0.012, 0, 0));
  EXPECT_EQ(describe(far.take()), Lines{});
}

TEST(SimTask, ARingLetGoAwayFromThePegsFallsToTheFloorAndIsADrop) {
  TaskScript script(box());
  grasp_at(script, Arm::left, near_rim(0));
  script.move(Arm::left, Vector3d(0.322, 0.02, kCarry));
  script.move(Arm::left, Vector3d(0.347, 0.0, kCarry));  // ring centre (0.355, 0)
  script.take();
  script.jaw(Arm::left, 40.0);
  const std::vector<TaskEvent> events = script.take();
  EXPECT_EQ(describe(events), (Lines{"release(left, ring 0, peg -1)", "dropped(left, ring 0, peg -1)",
                                     "error:drop(left, ring 0, peg -1)"}));
  const Ring& ring = box().rings[0];
  EXPECT_TRUE(script.ring_center(0).isApprox(Vector3d(0.355, 0.0, box().floor_z() + 0.5 * ring.thickness), 1e-9))
      << script.ring_center(0).transpose();
  EXPECT_EQ(script.task().peg_of(0), -1);
  // Lying on the floor it can be picked up again (its rim 2 mm above the floor).
  grasp_at(script, Arm::left, script.ring_center(0) - Vector3d(kRim, 0, 0));
  EXPECT_EQ(describe(script.take()), (Lines{"grasp(left, ring 0, peg -1)"}));
}

TEST(SimTask, ReleasedWithinThePegClearanceTheRingDropsOntoThePegAndStacks) {
  TaskScript script(box());
  // Ring 1 over peg 0 (where ring 0 lies), 2.5 mm off its axis: clearance 3 mm.
  grasp_at(script, Arm::left, near_rim(1));
  script.move(Arm::left, Vector3d(0.362, 0.02, kCarry));
  script.move(Arm::left, Vector3d(0.322, 0.0225, kCarry));
  script.take();
  script.jaw(Arm::left, 40.0);
  EXPECT_EQ(describe(script.take()), (Lines{"release(left, ring 1, peg -1)", "placed(left, ring 1, peg 0)"}));
  const Ring& ring = box().rings[1];
  const double on_ring_0 = box().rings[0].base_p_center.z() + 0.5 * box().rings[0].thickness + 0.5 * ring.thickness;
  EXPECT_NEAR(script.ring_center(1).z(), on_ring_0, 1e-9) << "it lies on ring 0";
  EXPECT_EQ(script.task().peg_of(1), 0);
  // 3.5 mm off the axis of an empty peg it does not go over it.
  TaskScript off(box());
  grasp_at(off, Arm::left, near_rim(0));
  off.move(Arm::left, Vector3d(0.322, 0.02, kCarry));
  off.move(Arm::left, Vector3d(0.322, -0.0235, kCarry));
  off.take();
  off.jaw(Arm::left, 40.0);
  EXPECT_EQ(errors_in(off.take()).size(), 1u);
  EXPECT_EQ(off.task().peg_of(0), -1);
}

TEST(SimTask, PullingAGraspedRingSidewaysOnItsPegIsAStretchOncePerEpisode) {
  TaskScript script(box());
  grasp_at(script, Arm::left, near_rim(0));
  script.take();
  // Limit: clearance (6 − 3 mm) + 1 mm = 4 mm of the ring centre off the peg axis.
  script.move(Arm::left, near_rim(0) - Vector3d(0.0039, 0, 0));
  EXPECT_EQ(describe(script.take()), Lines{}) << "3.9 mm is within the limit";
  script.move(Arm::left, near_rim(0) - Vector3d(0.0055, 0, 0));
  const std::vector<TaskEvent> pulled = script.take();
  ASSERT_EQ(describe(pulled), (Lines{"error:stretch_pegs(left, ring 0, peg 0)"}));
  EXPECT_NE(pulled[0].detail.find("peg 0"), std::string::npos) << pulled[0].detail;
  script.move(Arm::left, near_rim(0));
  script.move(Arm::left, near_rim(0) - Vector3d(0.005, 0, 0));
  EXPECT_EQ(describe(script.take()), (Lines{"error:stretch_pegs(left, ring 0, peg 0)"})) << "a new episode";
  // Dragged off the peg sideways and up, clear of it by the time it is
  // over the top: one stretch, nothing else.
  TaskScript drag(box());
  grasp_at(drag, Arm::left, near_rim(0));
  drag.take();
  drag.move(Arm::left, Vector3d(0.30, 0.05, -0.22));
  EXPECT_EQ(describe(drag.take()),
            (Lines{"error:stretch_pegs(left, ring 0, peg 0)"}));
  // Lifted straight up it is no stretch.
  TaskScript lift(box());
  grasp_at(lift, Arm::left, near_rim(0));
  lift.move(Arm::left, Vector3d(0.322, 0.02, kCarry));
  EXPECT_TRUE(errors_in(lift.take()).empty());
}

TEST(SimTask, BothToolsHoldingARingAndMovingApartIsAStretchDuringHandOff) {
  TaskScript script(box());
  const Vector3d rim = near_rim(0);
  grasp_at(script, Arm::left, rim);
  script.move(Arm::left, Vector3d(rim.x(), rim.y(), kCarry));
  script.move(Arm::left, Vector3d(rim.x(), 0.0, kCarry));
  script.jaw(Arm::right, 40.0);
  const Vector3d far_rim(rim.x() + 2 * kRim, 0.0, kCarry);
  script.move(Arm::right, far_rim);
  script.jaw(Arm::right, 0.0);
  script.take();
  script.move(Arm::right, far_rim + Vector3d(0.004, 0, 0));
  EXPECT_EQ(describe(script.take()), Lines{}) << "4 mm further apart is within the limit";
  script.move(Arm::right, far_rim + Vector3d(0.008, 0, 0));
  EXPECT_EQ(describe(script.take()), (Lines{"error:stretch_handoff(-, ring 0, peg -1)"}));
  script.move(Arm::right, far_rim + Vector3d(0.012, 0, 0));
  script.jaw(Arm::left, 40.0);
  EXPECT_EQ(describe(script.take()), (Lines{"release(left, ring 0, peg -1)", "handoff(right, ring 0, peg -1)"}))
      << "told once per hand-off";
  EXPECT_EQ(script.task().holder(0), Arm::right);
}

TEST(SimTask, ATipInAPegIsACollisionOncePerContact) {
  TaskScript script(box());
  const Vector3d in_peg_3(0.37, -0.02, -0.27);
  script.move(Arm::right, in_peg_3);
  std::vector<TaskEvent> events = script.take();
  ASSERT_EQ(describe(events), (Lines{"error:collision(right, ring -1, peg 3)"}));
  EXPECT_NE(events[0].detail.find("peg 3"), std::string::npos) << events[0].detail;
  script.move(Arm::right, in_peg_3 + Vector3d(0.001, 0, -0.01));
  EXPECT_EQ(describe(script.take()), Lines{}) << "the same contact";
  script.move(Arm::right, Vector3d(0.37, -0.03, -0.27));
  script.move(Arm::right, in_peg_3);
  EXPECT_EQ(describe(script.take()), (Lines{"error:collision(right, ring -1, peg 3)"}));
}

TEST(SimTask, ATipOnTheFloorIsACollision) {
  TaskScript script(box());
  script.move(Arm::left, Vector3d(0.30, 0.08, -0.2985));
  EXPECT_EQ(describe(script.take()), Lines{}) << "1.5 mm above the floor";
  script.move(Arm::left, Vector3d(0.30, 0.08, -0.2995));
  const std::vector<TaskEvent> events = script.take();
  ASSERT_EQ(describe(events), (Lines{"error:collision(left, ring -1, peg -1)"}));
  EXPECT_NE(events[0].detail.find("floor"), std::string::npos) << events[0].detail;
}

TEST(SimTask, TheTwoTipsMeetingIsACollision) {
  TaskScript script(box());
  script.move(Arm::left, Vector3d(0.35, 0.0025, -0.25));
  script.move(Arm::right, Vector3d(0.35, -0.0025, -0.25));
  EXPECT_EQ(describe(script.take()), Lines{}) << "5 mm apart";
  script.move(Arm::right, Vector3d(0.35, 0.0, -0.25));
  const std::vector<TaskEvent> events = script.take();
  ASSERT_EQ(describe(events), (Lines{"error:collision(-, ring -1, peg -1)"}));
  EXPECT_NE(events[0].detail.find("tool tips"), std::string::npos) << events[0].detail;
}

TEST(SimTask, AHeldRingHittingAnotherPegIsACollision) {
  TaskScript script(box());
  const Vector3d rim = near_rim(0);
  grasp_at(script, Arm::left, rim);
  script.move(Arm::left, Vector3d(rim.x(), rim.y(), kCarry));
  script.move(Arm::left, Vector3d(rim.x(), 0.0, kCarry));
  script.move(Arm::left, Vector3d(rim.x(), 0.0, -0.27));  // ring below the pegs' tops, between them
  script.take();
  script.move(Arm::left, Vector3d(rim.x(), -0.009, -0.27));  // towards peg 1
  const std::vector<TaskEvent> events = script.take();
  ASSERT_EQ(describe(events), (Lines{"error:collision(left, ring 0, peg 1)"}));
  EXPECT_NE(events[0].detail.find("ring 0 held by the left tool"), std::string::npos) << events[0].detail;
}

TEST(SimTask, ATipPushingAStrawMoreThan5MmIsAStrawDisplacementOncePerStraw) {
  TaskScript script(box());
  const Vector3d start = box().straws[1].base_p_center;  // front-right
  script.move(Arm::right, Vector3d(0.333, -0.03, -0.27));
  script.move(Arm::right, Vector3d(0.333, -0.03, start.z()));
  script.move(Arm::right, Vector3d(0.340, -0.03, start.z()));
  EXPECT_EQ(describe(script.take()), Lines{}) << "pushed 4.5 mm";
  EXPECT_NEAR(script.task().straw_center(1).x(), 0.3425, 1e-9) << "it rolls ahead of the tip";
  script.move(Arm::right, Vector3d(0.348, -0.03, start.z()));
  std::vector<TaskEvent> events = script.take();
  ASSERT_EQ(describe(events), (Lines{"error:straw(right, ring -1, peg 1)"}));
  EXPECT_NE(events[0].detail.find("straw 1"), std::string::npos) << events[0].detail;
  script.move(Arm::right, Vector3d(0.352, -0.03, start.z()));
  EXPECT_EQ(describe(script.take()), Lines{}) << "once per straw";
  EXPECT_NEAR(script.task().straw_center(1).x(), 0.3545, 1e-9);
  EXPECT_NEAR(script.task().straw_center(1).z(), start.z(), 1e-12) << "it stays on the floor";
  // Reset: the straw is back and its displacement is told again.
  script.move(Arm::right, Vector3d(0.333, -0.03, -0.27));
  script.reset();
  EXPECT_EQ(script.task().straw_center(1), start);
  script.move(Arm::right, Vector3d(0.333, -0.03, start.z()));
  script.move(Arm::right, Vector3d(0.348, -0.03, start.z()));
  EXPECT_EQ(describe(script.take()), (Lines{"error:straw(right, ring -1, peg 1)"}));
}

TEST(SimTask, ATouchIsToldOncePerRingUntilReset) {
  TaskScript script(box());
  const Vector3d rim = near_rim(0);
  script.move(Arm::left, Vector3d(rim.x(), rim.y(), -0.27));
  script.move(Arm::left, rim + Vector3d(0, 0, 0.003));
  const std::vector<TaskEvent> events = script.take();
  ASSERT_EQ(describe(events), (Lines{"touch(left, ring 0, peg 0)"}));
  EXPECT_GT(events[0].t, 0.0);
  script.move(Arm::left, Vector3d(rim.x(), rim.y(), -0.27));
  script.move(Arm::left, rim);
  script.move(Arm::right, near_rim(1) + Vector3d(2 * kRim, 0, 0.001));  // ring 1's far side
  EXPECT_EQ(describe(script.take()), (Lines{"touch(right, ring 1, peg 2)"}));
  script.move(Arm::left, Vector3d(rim.x(), rim.y(), -0.27));
  script.move(Arm::right, Vector3d(0.35, -0.045, -0.25));
  script.reset();
  script.move(Arm::left, rim);
  EXPECT_EQ(describe(script.take()), (Lines{"touch(left, ring 0, peg 0)"}));
}

TEST(SimTask, ResetPutsRingsBackAndForgetsWhoHeldThem) {
  TaskScript script(box());
  grasp_at(script, Arm::left, near_rim(0));
  script.move(Arm::left, Vector3d(0.322, 0.02, kCarry));
  script.move(Arm::left, Vector3d(0.30, 0.05, -0.22));
  EXPECT_EQ(describe(script.take()), (Lines{"touch(left, ring 0, peg 0)", "grasp(left, ring 0, peg 0)"}));
  script.reset();
  EXPECT_FALSE(script.task().holder(0));
  EXPECT_EQ(script.ring_center(0), box().rings[0].base_p_center);
  EXPECT_EQ(script.task().peg_of(0), 0);
  script.move(Arm::left, Vector3d(0.31, 0.05, -0.22));
  EXPECT_EQ(script.ring_center(0), box().rings[0].base_p_center) << "it no longer follows the tip";
  script.jaw(Arm::left, 40.0);
  EXPECT_EQ(describe(script.take()), Lines{}) << "opening holds nothing: no release";
}

TEST(SimTask, TheRimDistanceIsToTheRimCentreline) {
  const Ring& ring = box().rings[0];
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Vector3d(0.1, 0.2, 0.3);
  EXPECT_DOUBLE_EQ(peg_transfer::rim_radius(ring), 0.008);
  EXPECT_NEAR(peg_transfer::rim_distance(pose, ring, Vector3d(0.108, 0.2, 0.3)), 0.0, 1e-15);
  EXPECT_NEAR(peg_transfer::rim_distance(pose, ring, Vector3d(0.1, 0.2, 0.3)), 0.008, 1e-15);
  EXPECT_NEAR(peg_transfer::rim_distance(pose, ring, Vector3d(0.1, 0.211, 0.304)), 0.005, 1e-12);
  pose.linear() = Eigen::AngleAxisd(0.5 * 3.14159265358979323846, Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(peg_transfer::rim_distance(pose, ring, Vector3d(0.1, 0.2, 0.308)), 0.0, 1e-12)
      << "a ring standing up has its rim above its centre";
  EXPECT_NEAR(peg_transfer::ring_lowest_z(pose, ring), 0.3 - 0.010, 1e-12);
}

TEST(SimTask, EventKindKeysRoundTrip) {
  for (TaskEventKind kind : {TaskEventKind::touch, TaskEventKind::grasp, TaskEventKind::release,
                             TaskEventKind::placed, TaskEventKind::dropped, TaskEventKind::handoff,
                             TaskEventKind::error}) {
    EXPECT_EQ(parse_task_event_kind(key(kind)), kind) << key(kind);
  }
  EXPECT_EQ(key(TaskEventKind::handoff), "handoff");
  EXPECT_FALSE(parse_task_event_kind("Touch"));
  EXPECT_FALSE(parse_task_event_kind(""));
}

}  // namespace
}  // namespace lapsurgie::sim
