// The whole cycle (validation, mapping, speed limit, inverse map, supervisor)
// under random abuse: nothing non-finite or unverified is ever published, and
// every injected fault is reported.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "chain_fixtures.hpp"
#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/math/validation.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"

namespace lapsurgie::teleop {
namespace {

bool has_event(const CycleResult& result, Arm arm, std::string_view name) {
  for (const Event& e : result.events) {
    if (e.name == name && (!e.arm || *e.arm == arm)) return true;
  }
  return false;
}

// A published command must be a pose the instrument can take: a finite rigid
// wrist pose whose handle gives a valid chain within the hard angle bound.
void expect_verified(const TeleopConfig& config, Arm arm, const ArmCycle& out, double t) {
  ASSERT_TRUE(math::is_valid_transform(out.base_T_ee, 1e-9)) << "t " << t;
  ASSERT_TRUE(out.base_T_tt.matrix().allFinite()) << "t " << t;
  ASSERT_TRUE(std::isfinite(out.jaw) && out.jaw >= 0.0 && out.jaw <= config.arm(arm).profile.jaw_max + 1e-12);
  const auto& profile = config.arm(arm).profile;
  const kinematics::ForwardResult chain = kinematics::forward_map(
      profile, kinematics::handle_from_ee(profile, out.base_T_ee), config.arm(arm).base_p_rcm);
  ASSERT_TRUE(chain.ok()) << "t " << t << ": " << chain.error;
  ASSERT_LE(std::abs(chain.theta1), profile.theta_max + 1.0 * M_PI / 180.0);
  ASSERT_LE(std::abs(chain.theta2), profile.theta_max + 1.0 * M_PI / 180.0);
}

TEST(TeleopCycle, HundredThousandRandomCyclesPublishOnlyVerifiedCommands) {
  const TeleopConfig& config = default_config();
  TeleopCycle cycle(config);
  cycle.set_robot_operating_state(RobotOperatingState::enabled);
  auto engine = test::seeded_engine("TeleopCycleProperty", 31337);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double period = 1.0 / config.loop_rate;

  std::array<Eigen::Isometry3d, 2> master{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  Pedals pedals{false, true, false};
  bool link = true;
  double link_lost_at = 0.0;
  std::array<int, 2> expected_faults{0, 0}, reported_faults{0, 0};
  std::array<bool, 2> pending_fault{false, false};
  int published = 0;
  for (int k = 0; k < 100000; ++k) {
    const double t = k * period;
    for (Arm arm : kArms) {
      const std::size_t i = index_of(arm);
      const double roll = unit(engine);
      MasterSample sample{t, master[i], 0.3 + 0.2 * normal(engine) * 0.1};
      if (roll < 0.002) {
        sample.master_T_m.translation().x() = std::nan("");  // non-finite pose
        pending_fault[i] = true;
      } else if (roll < 0.004) {
        sample.master_T_m.linear() *= 1.5;  // non-unit rotation
        pending_fault[i] = true;
      } else if (roll < 0.006) {
        sample.master_T_m.translation().y() += 0.05;  // 50 mm jump
        pending_fault[i] = true;
      } else if (roll < 0.02) {
        continue;  // a dropped sample (occasionally long enough to go stale)
      } else {
        // Smooth master motion, 1–2 cm/s with a random walk.
        master[i].translation() += 1e-5 * Eigen::Vector3d(normal(engine), normal(engine), normal(engine));
        master[i].linear() = master[i].linear() *
                             Eigen::AngleAxisd(2e-4 * normal(engine), Eigen::Vector3d::UnitZ()).toRotationMatrix();
        sample.master_T_m = master[i];
      }
      if (pending_fault[i] && cycle.supervisor().state(arm) != ArmState::fault) {
        // Every injected latched fault must be reported this cycle.
        ++expected_faults[i];
      } else {
        pending_fault[i] = false;
      }
      cycle.on_master_sample(arm, sample);
    }
    // Pedal storms: the clutch flickers; the operator sometimes leaves.
    if (unit(engine) < 0.01) pedals.clutch = !pedals.clutch;
    if (unit(engine) < 0.001) pedals.operator_present = !pedals.operator_present;
    cycle.set_pedals(pedals);
    if (unit(engine) < 0.0005) {
      link = !link;
      if (!link) link_lost_at = t;
    }
    if (link) {
      for (Arm arm : kArms) cycle.on_measured_state(arm, t);
    }
    for (Arm arm : kArms) {
      if (unit(engine) < 0.01) cycle.request_engage(arm, unit(engine) < 0.8);
    }
    if (unit(engine) < 0.005) cycle.acknowledge();

    const CycleResult result = cycle.step(t);
    for (Arm arm : kArms) {
      const std::size_t i = index_of(arm);
      if (pending_fault[i]) {
        const bool reported = has_event(result, arm, "master_invalid_sample") ||
                              has_event(result, arm, "master_jump");
        EXPECT_TRUE(reported) << "t " << t << " arm " << to_string(arm);
        reported_faults[i] += reported ? 1 : 0;
        pending_fault[i] = false;
      }
      const ArmCycle& out = result.arm(arm);
      if (out.published) {
        ++published;
        expect_verified(config, arm, out, t);
        EXPECT_TRUE(out.state == ArmState::engaged || out.state == ArmState::clutched) << t;
      }
      if (!link && t - link_lost_at > config.limits.robot_link_deadline + 2 * period) {
        EXPECT_FALSE(out.published && out.fresh) << "fresh command without a robot link, t " << t;
      }
    }
  }
  EXPECT_GT(published, 1000) << "the property must be exercised while engaged";
  EXPECT_GT(expected_faults[0] + expected_faults[1], 100);
  EXPECT_EQ(reported_faults, expected_faults);
}

// Drives the left master along x, one cycle per call, with the robot linked.
class LeftArmDriver {
 public:
  explicit LeftArmDriver(TeleopCycle& cycle) : cycle_(cycle) {}
  ArmCycle run(double dx) {
    master_.translation().x() += dx;
    cycle_.on_master_sample(Arm::left, MasterSample{t_, master_, 0.0});
    for (Arm arm : kArms) cycle_.on_measured_state(arm, t_);
    const CycleResult result = cycle_.step(t_);
    t_ += 1.0 / cycle_.config().loop_rate;
    return result.arm(Arm::left);
  }

 private:
  TeleopCycle& cycle_;
  Eigen::Isometry3d master_ = Eigen::Isometry3d::Identity();
  double t_ = 0.0;
};

TEST(TeleopCycle, ScaleChangeCausesNoJump) {
  const TeleopConfig& config = default_config();
  TeleopCycle cycle(config);
  cycle.set_robot_operating_state(RobotOperatingState::enabled);
  cycle.set_pedals(Pedals{false, true, false});
  LeftArmDriver driver(cycle);
  auto run = [&](double dx) { return driver.run(dx); };
  run(0.0);
  cycle.request_engage(Arm::left, true);
  for (int i = 0; i < 50; ++i) run(0.0001);
  const Eigen::Vector3d before = run(0.0001).base_T_tt.translation();
  ASSERT_TRUE(cycle.set_scale(0.5));
  const Eigen::Vector3d after = run(0.0).base_T_tt.translation();
  EXPECT_LT((after - before).norm(), 1e-12);
  const Eigen::Vector3d moved = run(0.0002).base_T_tt.translation();  // 0.05 m/s at the tip
  const Eigen::Vector3d expected = 0.5 * config.base_T_cam.linear() * config.view_R_master * Eigen::Vector3d(0.0002, 0, 0);
  EXPECT_LT((moved - after - expected).norm(), 1e-9);
  EXPECT_FALSE(cycle.set_scale(2.0));
  EXPECT_FALSE(cycle.set_scale(std::nan("")));
}

TEST(TeleopCycle, CameraPedalHoldsTheInstrumentsLikeTheClutch) {
  const TeleopConfig& config = default_config();
  TeleopCycle cycle(config);
  cycle.set_robot_operating_state(RobotOperatingState::enabled);
  Pedals pedals{false, true, false};
  cycle.set_pedals(pedals);
  LeftArmDriver driver(cycle);
  auto run = [&](double dx) { return driver.run(dx); };
  run(0.0);
  cycle.request_engage(Arm::left, true);
  for (int i = 0; i < 20; ++i) run(0.0001);
  const Eigen::Vector3d held = run(0.0001).base_T_tt.translation();
  pedals.camera = true;
  cycle.set_pedals(pedals);
  for (int i = 0; i < 20; ++i) {
    const ArmCycle out = run(0.0002);
    EXPECT_EQ(out.state, ArmState::clutched);
    EXPECT_LT((out.base_T_tt.translation() - held).norm(), 1e-12);
  }
  pedals.camera = false;
  cycle.set_pedals(pedals);
  EXPECT_LT((run(0.0).base_T_tt.translation() - held).norm(), 1e-12) << "release re-anchors";
  EXPECT_EQ(run(0.0001).state, ArmState::engaged);
}

}  // namespace
}  // namespace lapsurgie::teleop
