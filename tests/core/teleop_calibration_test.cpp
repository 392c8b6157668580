// The loop and its RCM calibration: an arm without a valid calibration stays
// disabled and says why; a new port disengages and is used; a new
// endoscope registration disengages and re-anchors in the new view.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"

namespace lapsurgie::teleop {
namespace {

const Event* find_event(const CycleResult& result, Arm arm, std::string_view name) {
  for (const Event& e : result.events) {
    if (e.name == name && e.arm && *e.arm == arm) return &e;
  }
  return nullptr;
}

// Both masters held still (left moves along x on request), the robot linked and enabled.
class Rig {
 public:
  Rig() : cycle(default_config()) {
    cycle.set_robot_operating_state(RobotOperatingState::enabled);
    cycle.set_pedals(Pedals{false, true, false});
  }
  CycleResult run(double left_dx = 0.0) {
    left_.translation().x() += left_dx;
    cycle.on_master_sample(Arm::left, MasterSample{t_, left_, 0.0});
    cycle.on_master_sample(Arm::right, MasterSample{t_, Eigen::Isometry3d::Identity(), 0.0});
    for (Arm arm : kArms) cycle.on_measured_state(arm, t_);
    CycleResult result = cycle.step(t_);
    t_ += 1.0 / cycle.config().loop_rate;
    return result;
  }
  TeleopCycle cycle;

 private:
  Eigen::Isometry3d left_ = Eigen::Isometry3d::Identity();
  double t_ = 0.0;
};

const std::string kMissing = "no valid RCM calibration: /cal/rcm.json is missing";

TEST(TeleopCalibration, AnArmWithoutAValidRcmCalibrationStaysDisabledAndSaysWhy) {
  Rig rig;
  rig.cycle.set_rcm_calibration(Arm::left, RcmCalibration{false, {}, kMissing});
  rig.run();
  rig.cycle.request_engage(Arm::left, true);
  rig.cycle.request_engage(Arm::right, true);
  const CycleResult result = rig.run();
  EXPECT_EQ(result.arm(Arm::left).state, ArmState::disabled);
  EXPECT_FALSE(result.arm(Arm::left).published);
  const Event* waiting = find_event(result, Arm::left, transition_events::engage_waiting);
  ASSERT_NE(waiting, nullptr);
  EXPECT_EQ(waiting->message, "left engage pending: " + kMissing) << "the calibration is all that is missing";
  EXPECT_EQ(result.arm(Arm::right).state, ArmState::engaged) << "the other arm is not held back";
}

TEST(TeleopCalibration, LosingTheCalibrationDisablesAReadyArmWithTheReason) {
  Rig rig;
  ASSERT_EQ(rig.run().arm(Arm::left).state, ArmState::ready);
  rig.cycle.set_rcm_calibration(Arm::left, RcmCalibration{false, {}, "no valid RCM calibration: rcm.json is 25.0 h old"});
  const CycleResult result = rig.run();
  EXPECT_EQ(result.arm(Arm::left).state, ArmState::disabled);
  const Event* invalid = find_event(result, Arm::left, transition_events::calibration_invalid);
  ASSERT_NE(invalid, nullptr);
  EXPECT_EQ(invalid->message, "left no valid RCM calibration: rcm.json is 25.0 h old; disengaged, disabled");
}

TEST(TeleopCalibration, ANewPortDisengagesAndIsUsedByTheInverseMapping) {
  Rig rig;
  rig.run();
  rig.cycle.request_engage(Arm::left, true);
  for (int i = 0; i < 20; ++i) ASSERT_FALSE(rig.run(0.0001).arm(Arm::left).state == ArmState::fault);
  ASSERT_EQ(rig.run().arm(Arm::left).state, ArmState::engaged);
  const Eigen::Vector3d port = default_config().arm(Arm::left).base_p_rcm + Eigen::Vector3d(0.001, -0.002, 0.0);
  rig.cycle.set_rcm_calibration(Arm::left, RcmCalibration{true, port, {}});
  EXPECT_EQ(rig.run().arm(Arm::left).state, ArmState::ready) << "a new RCM under an engaged arm disengages it";
  EXPECT_EQ(rig.cycle.config().arm(Arm::left).base_p_rcm, port);

  rig.cycle.request_engage(Arm::left, true);
  ArmCycle out = rig.run(0.0001).arm(Arm::left);
  for (int i = 0; i < 5 && !out.published; ++i) out = rig.run(0.0001).arm(Arm::left);
  ASSERT_EQ(out.state, ArmState::engaged);
  ASSERT_TRUE(out.published);
  const auto& profile = default_config().arm(Arm::left).profile;
  const kinematics::ForwardResult chain =
      kinematics::forward_map(profile, kinematics::handle_from_ee(profile, out.base_T_ee), port);
  ASSERT_TRUE(chain.ok()) << chain.error;
  EXPECT_LT((chain.base_T_tt.translation() - out.base_T_tt.translation()).norm(), 1e-6)
      << "the published wrist reaches the target through the new port";
}

TEST(TeleopCalibration, ANewRegistrationDisengagesAndTheNextEngageMovesInTheNewView) {
  Rig rig;
  rig.run();
  rig.cycle.request_engage(Arm::left, true);
  for (int i = 0; i < 5; ++i) rig.run();
  ASSERT_EQ(rig.run().arm(Arm::left).state, ArmState::engaged);
  Eigen::Isometry3d base_T_cam = default_config().base_T_cam;
  base_T_cam.linear() = Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix() * base_T_cam.linear();
  Eigen::Isometry3d skewed = base_T_cam;
  skewed.linear() *= 1.1;
  EXPECT_FALSE(rig.cycle.set_base_T_cam(skewed)) << "not a rigid transform";
  ASSERT_TRUE(rig.cycle.set_base_T_cam(base_T_cam));
  EXPECT_EQ(rig.run().arm(Arm::left).state, ArmState::ready);

  rig.cycle.request_engage(Arm::left, true);
  for (int i = 0; i < 5; ++i) rig.run();
  const Eigen::Vector3d before = rig.run().arm(Arm::left).base_T_tt.translation();
  const Eigen::Vector3d after = rig.run(0.0002).arm(Arm::left).base_T_tt.translation();
  const Eigen::Vector3d expected = default_config().scale * base_T_cam.linear() * default_config().view_R_master *
                                   Eigen::Vector3d(0.0002, 0.0, 0.0);
  EXPECT_LT((after - before - expected).norm(), 1e-9);
}

}  // namespace
}  // namespace lapsurgie::teleop
