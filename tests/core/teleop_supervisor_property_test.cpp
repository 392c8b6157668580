// The safety supervisor of teleop.md: a seeded property test of random
// cycles through exactly the calls a loop makes, against the test's own
// model of teleop.md's rules. The scenario tests: teleop_supervisor_test.cpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "chain_fixtures.hpp"
#include "lapsurgie/math/validation.hpp"
#include "lapsurgie/teleop/supervisor.hpp"
#include "teleop_supervisor_fixtures.hpp"

namespace {

using lapsurgie::kinematics::InverseResult;
using lapsurgie::kinematics::Status;
using namespace lapsurgie::teleop;
using lapsurgie::test::failed;
using lapsurgie::test::has_event;
using lapsurgie::test::kDt;
using lapsurgie::test::kNaN;
using lapsurgie::test::pose_at;
using lapsurgie::test::solved;

}  // namespace

// ---- property test ----------------------------------------------------------
// Random cycles through exactly the calls a loop makes. Invariants: every
// published pose is finite, orthonormal and either this cycle's validated
// solution or the last one published in this engagement; every injected fault
// produced its event (or its cause was already active); states follow teleop.md.

namespace {

enum class SampleKind { good, non_finite, non_unit, gripper, jump, delayed };

struct ArmModel {
  Eigen::Vector3d master = Eigen::Vector3d::Zero();
  std::optional<std::pair<double, Eigen::Vector3d>> consistent;  // the jump reference
  bool link = true;
  bool calibration = true;
  int dropout = 0;
  std::optional<Eigen::Isometry3d> last_fresh;
  bool fresh_before = false;
  bool link_up_before = false;
  std::array<bool, kFaultCauseCount> ongoing{};
};

bool contains(const std::vector<FaultCause>& causes, FaultCause cause) {
  return std::find(causes.begin(), causes.end(), cause) != causes.end();
}

}  // namespace

TEST(TeleopSupervisor, PropertyRandomCyclesPublishOnlyValidatedPosesAndReportEveryFault) {
  auto engine = lapsurgie::test::seeded_engine("TeleopSupervisor.Property", 20240611);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto chance = [&](double p) { return unit(engine) < p; };
  Supervisor sup;
  const LimitsConfig limits = sup.limits();
  Pedals pedals{false, true, false};
  RobotOperatingState robot = RobotOperatingState::enabled;
  std::array<ArmModel, 2> models;
  std::map<std::string, long> seen;
  long engaged_decisions = 0;
  long fresh_publishes = 0;
  int pedal_storm = 0;
  constexpr int kCycles = 100000;

  for (int cycle = 0; cycle < kCycles; ++cycle) {
    const double t = (cycle + 1) * kDt;
    std::vector<Event> cycle_events;
    const auto drain = [&] {
      std::vector<Event> events = sup.drain_events();
      for (const Event& e : events) ++seen[e.name];
      cycle_events.insert(cycle_events.end(), events.begin(), events.end());
      return events;
    };
    if (pedal_storm > 0 || chance(0.001)) pedal_storm = pedal_storm > 0 ? pedal_storm - 1 : 50;
    if (chance(pedal_storm > 0 ? 0.5 : 0.005)) pedals.clutch = !pedals.clutch;
    if (chance(pedals.operator_present ? 0.0005 : 0.01)) pedals.operator_present ^= true;
    if (robot == RobotOperatingState::enabled ? chance(0.0003) : chance(0.01)) {
      robot = robot != RobotOperatingState::enabled
                  ? RobotOperatingState::enabled
                  : (chance(0.5) ? RobotOperatingState::fault : RobotOperatingState::disabled);
    }
    const bool acknowledged = chance(0.02);
    if (acknowledged) sup.acknowledge();
    sup.set_pedals(pedals);
    sup.set_robot_operating_state(robot);

    for (Arm arm : kArms) {
      ArmModel& m = models[index_of(arm)];
      if (chance(m.link ? 0.0005 : 0.02)) m.link = !m.link;
      if (chance(m.calibration ? 0.0002 : 0.02)) m.calibration = !m.calibration;
      sup.set_calibration_valid(arm, m.calibration);
      if (m.link) sup.note_measured_state(arm, t);
      if (chance(0.02)) sup.request_engage(arm, chance(0.8));
      if (m.dropout > 0) { --m.dropout; continue; }
      if (chance(0.002)) { m.dropout = 5 + static_cast<int>(engine() % 30); continue; }

      const double r = unit(engine);
      const SampleKind kind = r < 0.001 ? SampleKind::non_finite : r < 0.002 ? SampleKind::non_unit
                              : r < 0.003 ? SampleKind::gripper  : r < 0.004 ? SampleKind::jump
                              : r < 0.006 ? SampleKind::delayed  : SampleKind::good;
      if (kind == SampleKind::jump) {
        m.master += (0.021 + 0.04 * unit(engine)) * Eigen::Vector3d::Random().normalized();
      } else {
        m.master += 0.0003 * Eigen::Vector3d(normal(engine), normal(engine), normal(engine));
      }
      MasterSample s{t, pose_at(m.master), 0.3};
      s.master_T_m.linear() = lapsurgie::test::random_rotation(engine);
      if (kind == SampleKind::delayed) s.t = t - 0.021 - 0.04 * unit(engine);
      if (kind == SampleKind::gripper) s.gripper = chance(0.5) ? 1.7 : -0.6;
      if (kind == SampleKind::non_unit) s.master_T_m.linear() *= 1.0 + 0.01 * (1.0 + unit(engine));
      if (kind == SampleKind::non_finite) {
        const double bad = chance(0.5) ? kNaN : std::numeric_limits<double>::infinity();
        if (chance(0.5)) s.master_T_m.translation().z() = bad; else s.master_T_m.linear()(1, 2) = bad;
      }
      // The expected verdict, from teleop.md's rules and the test's own reference.
      SampleRejection expected = SampleRejection::none;
      if (kind == SampleKind::non_finite || kind == SampleKind::non_unit) {
        expected = SampleRejection::invalid;
      } else if (kind == SampleKind::gripper) {
        expected = SampleRejection::gripper_out_of_range;
      } else if (m.consistent && s.t <= m.consistent->first) {
        expected = SampleRejection::out_of_order;
      } else {
        const auto previous = m.consistent;
        m.consistent = std::make_pair(s.t, m.master);
        if (t - s.t > limits.master_staleness) {
          expected = SampleRejection::stale;
        } else if (previous && s.t - previous->first <= limits.master_staleness &&
                   (m.master - previous->second).norm() > limits.master_jump) {
          expected = SampleRejection::jump;
        }
      }
      const std::vector<FaultCause> active_before = sup.active_latched_faults(arm);
      const bool fresh_before = sup.master_fresh(arm, t);
      const SampleCheck check = sup.check_master_sample(arm, s, t);
      const std::vector<Event> events = drain();
      ASSERT_EQ(check.reason, expected) << "cycle " << cycle << ": " << check.message;
      const std::optional<FaultCause> fault =
          expected == SampleRejection::invalid ? std::optional(FaultCause::master_invalid_sample)
          : expected == SampleRejection::gripper_out_of_range
              ? std::optional(FaultCause::master_gripper_out_of_range)
          : expected == SampleRejection::jump ? std::optional(FaultCause::master_jump)
                                              : std::nullopt;
      if (fault) {
        ASSERT_EQ(sup.state(arm), ArmState::fault) << "cycle " << cycle;
        if (!contains(active_before, *fault)) {
          ASSERT_TRUE(has_event(events, event_name(*fault), arm)) << "cycle " << cycle;
        }
      }
      if (expected == SampleRejection::stale && fresh_before) {
        ASSERT_TRUE(has_event(events, "master_stale", arm)) << "cycle " << cycle;
      }
    }

    std::array<ArmState, 2> before{};
    std::array<std::vector<FaultCause>, 2> active_before;
    for (Arm arm : kArms) {
      before[index_of(arm)] = sup.state(arm);
      active_before[index_of(arm)] = sup.active_latched_faults(arm);
    }
    const CycleEdges edges = sup.update(t);
    drain();
    for (Arm arm : kArms) {
      ArmModel& m = models[index_of(arm)];
      const ArmState was = before[index_of(arm)];
      const ArmState now = sup.state(arm);
      const std::string where = "cycle " + std::to_string(cycle) + " " + std::string(to_string(arm));
      if (m.link_up_before && !sup.robot_link_up(arm, t) && was != ArmState::disabled) {
        ASSERT_EQ(now, ArmState::fault) << where;
        ASSERT_TRUE(has_event(cycle_events, "robot_link_lost", arm) ||
                    contains(active_before[index_of(arm)], FaultCause::robot_link_lost))
            << where;
      }
      m.link_up_before = sup.robot_link_up(arm, t);
      if (m.fresh_before && !sup.master_fresh(arm, t)) {
        ASSERT_TRUE(has_event(cycle_events, "master_stale", arm)) << where;
      }
      if (robot != RobotOperatingState::enabled &&
          (was == ArmState::ready || was == ArmState::engaged || was == ArmState::clutched)) {
        ASSERT_TRUE(now == ArmState::disabled || now == ArmState::fault) << where;
        if (now == ArmState::disabled) {
          ASSERT_TRUE(has_event(cycle_events, "robot_fault", arm) ||
                      has_event(cycle_events, "robot_disabled", arm)) << where;
        }
      }
      if (!pedals.operator_present) {
        ASSERT_TRUE(now != ArmState::engaged && now != ArmState::clutched) << where;
      }
      std::vector<FaultCause> persisting = active_before[index_of(arm)];  // at the acknowledge
      if (sup.robot_link_up(arm, t)) std::erase(persisting, FaultCause::robot_link_lost);
      if (was == ArmState::fault && (!acknowledged || !persisting.empty())) {
        ASSERT_EQ(now, ArmState::fault) << where;  // latched until acknowledged
      }
      ASSERT_EQ(now == ArmState::fault, !sup.latched_faults(arm).empty()) << where;
      if (edges.arm(arm).entered_engaged) m.last_fresh.reset();

      // The inverse mapping of this cycle, sometimes wrong in every way it can be.
      const double r = unit(engine);
      Eigen::Isometry3d offered = pose_at(0.05 * Eigen::Vector3d::Random());
      offered.linear() = lapsurgie::test::random_rotation(engine);
      InverseResult inverse = r < 0.05   ? solved(Status::limited, offered)
                              : r < 0.10 ? failed(Status::unreachable)
                              : r < 0.13 ? failed(Status::invalid)
                                         : solved(Status::ok, offered);
      if (r >= 0.13 && r < 0.16) inverse.base_T_ee->translation().x() = kNaN;
      if (r >= 0.16 && r < 0.18) inverse.base_T_ee->linear() *= 1.001;
      const bool valid = (r < 0.05 || r >= 0.18);
      const bool clamped = chance(0.05);
      const PublishDecision d = sup.decide(arm, inverse, clamped, t);
      const std::vector<Event> events = drain();
      if (d.publish) {
        ASSERT_TRUE(now == ArmState::engaged || now == ArmState::clutched) << where;
        ASSERT_TRUE(lapsurgie::math::is_valid_transform(d.base_T_ee, 1e-6)) << where;
        ASSERT_TRUE(d.base_T_h1.matrix().allFinite()) << where;
        if (d.fresh) {
          ASSERT_EQ(now, ArmState::engaged) << where;
          ASSERT_TRUE(valid) << where;
          ASSERT_TRUE(d.base_T_ee.matrix() == offered.matrix()) << where;
          m.last_fresh = d.base_T_ee;
          ++fresh_publishes;
        } else {
          ASSERT_TRUE(m.last_fresh.has_value()) << where;
          ASSERT_TRUE(d.base_T_ee.matrix() == m.last_fresh->matrix()) << where;
        }
      } else {
        ASSERT_FALSE(now == ArmState::engaged && valid) << where;
        ASSERT_FALSE(now == ArmState::clutched && m.last_fresh) << where;
      }
      if (now != ArmState::engaged && now != ArmState::clutched) m.last_fresh.reset();
      if (now == ArmState::engaged) {
        ++engaged_decisions;
        const std::array<std::pair<FaultCause, bool>, 4> conditions{{
            {FaultCause::tip_speed_clamped, clamped},
            {FaultCause::inverse_limited, r < 0.05},
            {FaultCause::inverse_unreachable, r >= 0.05 && r < 0.10},
            {FaultCause::inverse_invalid, r >= 0.10 && r < 0.18},
        }};
        for (const auto& [cause, condition] : conditions) {
          if (condition && !m.ongoing[static_cast<std::size_t>(cause)]) {
            ASSERT_TRUE(has_event(events, event_name(cause), arm)) << where;  // the onset
          }
          m.ongoing[static_cast<std::size_t>(cause)] = condition;
        }
      } else {
        m.ongoing.fill(false);
      }
      m.fresh_before = sup.master_fresh(arm, t);
    }
  }
  std::cout << "[ stats    ] engaged decisions " << engaged_decisions << ", fresh publishes "
            << fresh_publishes << "; events:";
  for (const auto& [name, count] : seen) std::cout << ' ' << name << '=' << count;
  std::cout << '\n';
  EXPECT_GT(engaged_decisions, kCycles / 5);  // not vacuous
  for (const FaultRow& row : kFaultTable) {
    EXPECT_GT(seen[std::string(row.event_name)], 0) << row.event_name << " never exercised";
  }
}
