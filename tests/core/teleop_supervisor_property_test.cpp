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

enum class SampleKind {
  good, non_finite, non_unit, gripper, jump, delayed,
  stamp_future, stamp_backwards, stamp_repeated, gripper_missing, gripper_stale,
};
constexpr std::int64_t kEpochNs = 1'765'000'000'000'000'000;  // a wall clock in 2025
std::int64_t wall_ns(double t) { return kEpochNs + static_cast<std::int64_t>(std::llround(t * 1e9)); }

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
  std::optional<std::int64_t> last_stamp;   // of the last consistent sample
  bool gripper_fresh = true;                // of the last accepted sample
  double gripper_t = 0.0;
  Eigen::Isometry3d walk = lapsurgie::test::kGood;  // the inverse map's answers wander from here
  // The robot: where it was last sent, unless it is off track (pushed, stuck).
  Eigen::Isometry3d robot = lapsurgie::test::kGood;
  int off_track = 0;        // cycles left off track
  std::optional<Eigen::Isometry3d> measured_sent;  // the supervisor's measured wrist
  std::optional<double> exceeded_since;            // measured too far from the command since
  std::optional<Eigen::Isometry3d> last_commanded;  // while the link has been up
  std::optional<std::pair<double, Eigen::Isometry3d>> last_published;  // this engagement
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
  constexpr double kVideoHold = 0.25;
  sup.set_video_supervision(kVideoHold);
  int video_dropout = 0;
  std::optional<double> last_frame;
  bool busy = false;
  long step_checks = 0;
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
    if (busy ? chance(0.02) : chance(0.0002)) busy = !busy;
    sup.set_robot_readiness(true, busy);
    if (video_dropout > 0) {
      --video_dropout;
    } else if (chance(0.0004)) {
      video_dropout = 50 + static_cast<int>(engine() % 250);  // up to 0.6 s without a picture
    } else {
      sup.note_frame_presented(t);
      last_frame = t;
    }
    const bool internal_error = chance(0.0001);
    if (internal_error) sup.report_internal_error("injected", t);
    // A second master writer: of one arm's topics, or of a pedal (both arms).
    const bool second_writer = chance(0.0001);
    const std::optional<Arm> second_writer_arm =
        !second_writer || chance(0.5) ? std::nullopt : std::optional<Arm>(chance(0.5) ? Arm::left : Arm::right);
    if (second_writer) sup.report_master_second_writer(second_writer_arm, "injected", t);

    for (Arm arm : kArms) {
      ArmModel& m = models[index_of(arm)];
      if (chance(m.link ? 0.0005 : 0.02)) m.link = !m.link;
      if (chance(m.calibration ? 0.0002 : 0.02)) m.calibration = !m.calibration;
      // Half the lost calibrations are only expired (the arm stays engaged).
      if (m.calibration) {
        sup.set_calibration_valid(arm, true);
      } else {
        sup.set_calibration(arm, false, "rcm.json expired", cycle % 2 == 0);
      }
      if (m.off_track > 0) {
        --m.off_track;
      } else if (chance(0.0003)) {
        m.off_track = 100 + static_cast<int>(engine() % 200);
      }
      Eigen::Isometry3d measured = m.robot;
      if (m.off_track > 0) measured.translation().y() += 0.03;
      if (m.link) {
        sup.note_measured_state(arm, t, measured);
        m.measured_sent = measured;
      }
      if (chance(0.02)) sup.request_engage(arm, chance(0.8));
      if (m.dropout > 0) { --m.dropout; continue; }
      if (chance(0.002)) { m.dropout = 5 + static_cast<int>(engine() % 30); continue; }

      const double r = unit(engine);
      const SampleKind kind = r < 0.001 ? SampleKind::non_finite : r < 0.002 ? SampleKind::non_unit
                              : r < 0.003 ? SampleKind::gripper  : r < 0.004 ? SampleKind::jump
                              : r < 0.006 ? SampleKind::delayed  : r < 0.007 ? SampleKind::stamp_future
                              : r < 0.008 ? SampleKind::stamp_backwards
                              : r < 0.009 ? SampleKind::stamp_repeated
                              : r < 0.011 ? SampleKind::gripper_missing
                              : r < 0.013 ? SampleKind::gripper_stale : SampleKind::good;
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
      s.receive_wall_ns = wall_ns(t);
      s.stamp_ns = wall_ns(s.t) - 300'000;  // sent 0.3 ms before it arrived
      if (kind == SampleKind::stamp_future) s.stamp_ns = wall_ns(t) + 60'000'000 + static_cast<std::int64_t>(engine() % 1'000'000'000);
      if (kind == SampleKind::stamp_backwards && m.last_stamp) s.stamp_ns = *m.last_stamp - 1 - static_cast<std::int64_t>(engine() % 5'000'000);
      if (kind == SampleKind::stamp_repeated && m.last_stamp) s.stamp_ns = *m.last_stamp;
      if (kind == SampleKind::gripper_missing) s.gripper_valid = false;
      if (kind == SampleKind::gripper_stale) s.gripper_t = t - 0.021 - 0.1 * unit(engine);
      // The expected verdict, from teleop.md's rules and the test's own reference.
      SampleRejection expected = SampleRejection::none;
      if (kind == SampleKind::non_finite || kind == SampleKind::non_unit ||
          kind == SampleKind::stamp_future) {
        expected = SampleRejection::invalid;
      } else if (kind == SampleKind::gripper) {
        expected = SampleRejection::gripper_out_of_range;
      } else if (m.consistent && s.t <= m.consistent->first) {
        expected = SampleRejection::out_of_order;
      } else if (m.last_stamp && s.stamp_ns < *m.last_stamp) {
        expected = SampleRejection::out_of_order;
      } else if (m.last_stamp && s.stamp_ns == *m.last_stamp) {
        expected = SampleRejection::repeated_stamp;
      } else {
        const auto previous = m.consistent;
        m.consistent = std::make_pair(s.t, m.master);
        m.last_stamp = s.stamp_ns;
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
      if (expected == SampleRejection::none) {
        m.gripper_fresh = s.gripper_valid;
        m.gripper_t = s.gripper_t.value_or(s.t);
      }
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
      const bool video_fresh = last_frame && t - *last_frame <= kVideoHold;
      const bool was_engaged = was == ArmState::engaged || was == ArmState::clutched;
      if (!video_fresh) {  // blind: nothing follows the master
        ASSERT_TRUE(now != ArmState::engaged && now != ArmState::clutched) << where;
        if (was_engaged) ASSERT_TRUE(now == ArmState::fault || now == ArmState::disabled) << where;
      }
      if (busy && (was == ArmState::ready || was_engaged)) {
        ASSERT_TRUE(now == ArmState::disabled || now == ArmState::fault) << where;
      }
      if (internal_error && !acknowledged) ASSERT_EQ(now, ArmState::fault) << where;
      if (second_writer && (!second_writer_arm || *second_writer_arm == arm) && !acknowledged) {
        ASSERT_EQ(now, ArmState::fault) << where;
      }
      // Tracking: the model's own account of how long the robot has been away from its command.
      if (was_engaged && m.last_published && m.measured_sent &&
          (m.measured_sent->translation() - m.last_published->second.translation()).norm() >
              limits.tracking_error_position) {
        if (!m.exceeded_since) m.exceeded_since = t;
        if (t - *m.exceeded_since > limits.tracking_error_window) {
          ASSERT_TRUE(now != ArmState::engaged && now != ArmState::clutched) << where;
          ASSERT_TRUE(has_event(cycle_events, "tracking_error", arm) || now != ArmState::fault ||
                      contains(active_before[index_of(arm)], FaultCause::tracking_error) ||
                      !sup.latched_faults(arm).empty()) << where;
        }
      } else {
        m.exceeded_since.reset();
      }
      if (!sup.robot_link_up(arm, t) || robot != RobotOperatingState::enabled || busy) m.last_commanded.reset();
      if (edges.arm(arm).entered_engaged) {
        // Engaged only with a picture, and where the robot was last sent
        // (after a new link, its first-engage pose is the caller's to judge).
        ASSERT_TRUE(video_fresh) << where;
        ASSERT_TRUE(m.measured_sent.has_value()) << where;
        if (m.last_commanded) {
          ASSERT_LE((m.measured_sent->translation() - m.last_commanded->translation()).norm(),
                    limits.engage_agreement_position) << where;
        }
        m.last_published = std::make_pair(t, *m.measured_sent);
        m.exceeded_since.reset();
      }
      std::vector<FaultCause> persisting = active_before[index_of(arm)];  // at the acknowledge
      if (sup.robot_link_up(arm, t)) std::erase(persisting, FaultCause::robot_link_lost);
      if (was == ArmState::fault && (!acknowledged || !persisting.empty())) {
        ASSERT_EQ(now, ArmState::fault) << where;  // latched until acknowledged
      }
      ASSERT_EQ(now == ArmState::fault, !sup.latched_faults(arm).empty()) << where;
      if (edges.arm(arm).entered_engaged) m.last_fresh.reset();

      // The inverse mapping of this cycle, sometimes wrong in every way it can
      // be: mostly a small step from its last answer, now and then a leap.
      const double r = unit(engine);
      const bool leap = chance(0.01);
      Eigen::Isometry3d offered = m.walk;
      if (leap) {
        offered = pose_at(0.05 * Eigen::Vector3d::Random());
        offered.linear() = lapsurgie::test::random_rotation(engine);
      } else {
        offered.translation() += 0.0008 * unit(engine) * Eigen::Vector3d::Random().normalized();
        offered.linear() = (Eigen::AngleAxisd(0.008 * unit(engine), Eigen::Vector3d::Random().normalized()) *
                            offered.linear()).normalized();
      }
      Eigen::Isometry3d normalised = offered;
      normalised.linear() = Eigen::Quaterniond(offered.linear()).normalized().toRotationMatrix();
      offered = normalised;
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
      if (d.publish && d.fresh) m.walk = offered;
      bool step_needed = false;
      if (d.publish) {
        // The last stage: never a wrist step beyond the speed limits, whatever
        // the inverse map offered (leaps included).
        ASSERT_TRUE(m.last_published.has_value()) << where;
        const auto& [previous_t, previous] = *m.last_published;
        const double dt = t > previous_t ? t - previous_t : 0.002;  // the engage cycle's allowance
        const double step = (d.base_T_ee.translation() - previous.translation()).norm();
        const double angle = Eigen::Quaterniond(previous.linear()).angularDistance(Eigen::Quaterniond(d.base_T_ee.linear()));
        ASSERT_LE(step, limits.wrist_step_speed * dt + 1e-9) << where;
        ASSERT_LE(angle, limits.wrist_step_angular_speed * dt + 1e-6) << where;
        ++step_checks;
        if (d.fresh) {
          const double offered_step = (offered.translation() - previous.translation()).norm();
          const double offered_angle =
              Eigen::Quaterniond(previous.linear()).angularDistance(Eigen::Quaterniond(offered.linear()));
          step_needed = offered_step > limits.wrist_step_speed * dt || offered_angle > limits.wrist_step_angular_speed * dt;
          ASSERT_EQ(d.step_clamped, step_needed) << where;
        }
        if (d.fresh) m.last_published = std::make_pair(t, d.base_T_ee);  // a hold repeats it
        m.robot = d.base_T_ee;  // the robot goes where it is sent (off track: beside it)
        m.last_commanded = d.base_T_ee;
      }
      if (d.publish) {
        ASSERT_TRUE(now == ArmState::engaged || now == ArmState::clutched) << where;
        ASSERT_TRUE(lapsurgie::math::is_valid_transform(d.base_T_ee, 1e-6)) << where;
        ASSERT_TRUE(d.base_T_h1.matrix().allFinite()) << where;
        if (d.fresh) {
          ASSERT_EQ(now, ArmState::engaged) << where;
          ASSERT_TRUE(valid) << where;
          if (!d.step_clamped) ASSERT_TRUE(d.base_T_ee.matrix() == offered.matrix()) << where;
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
      if (now != ArmState::engaged && now != ArmState::clutched) {
        m.last_fresh.reset();
        m.last_published.reset();
      }
      if (now == ArmState::engaged) {
        ++engaged_decisions;
        const bool gripper_stale = !m.gripper_fresh || t - m.gripper_t > limits.master_staleness;
        ASSERT_EQ(d.hold_jaw, gripper_stale) << where;
        const std::array<std::pair<FaultCause, bool>, 6> conditions{{
            {FaultCause::master_gripper_stale, gripper_stale},
            {FaultCause::command_step_clamped, step_needed},
            {FaultCause::tip_speed_clamped, clamped},
            {FaultCause::inverse_limited, r < 0.05},
            {FaultCause::inverse_unreachable, r >= 0.05 && r < 0.10},
            {FaultCause::inverse_invalid, r >= 0.10 && r < 0.18},
        }};
        for (const auto& [cause, condition] : conditions) {
          if (condition && !m.ongoing[static_cast<std::size_t>(cause)]) {
            ASSERT_TRUE(has_event(events, event_name(cause), arm)) << where << " " << event_name(cause);  // the onset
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
  std::cout << "[ stats    ] wrist steps checked " << step_checks << '\n';
  EXPECT_GT(engaged_decisions, kCycles / 5);  // not vacuous
  EXPECT_GT(step_checks, kCycles / 5);
  for (const FaultRow& row : kFaultTable) {
    EXPECT_GT(seen[std::string(row.event_name)], 0) << row.event_name << " never exercised";
  }
}
