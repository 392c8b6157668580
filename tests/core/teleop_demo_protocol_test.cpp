// The demo's peg-transfer protocol end to end in one process: the demo's
// master script through the console's own cycle (TeleopCycle, as
// lapsurgie-replay runs it), each published servo_cp and jaw submitted to
// the simulator, the simulator's measured wrist fed back. One full cycle
// must hand both rings over and place them on the opposite pegs, then back,
// with the simulator's task rules reporting no error (docs/study.md "The
// demo's protocol").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "servo_command.hpp"
#include "lapsurgie/sim/patient_simulator.hpp"
#include "lapsurgie/sim/peg_transfer_geometry.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/demo_script.hpp"
#include "lapsurgie/teleop/master_script.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"
#include "demo_script_lines.hpp"

namespace lapsurgie::teleop {
namespace {

using sim::TaskEvent;
using sim::TaskEventKind;

constexpr int kFrontLeft = 0, kFrontRight = 1, kBackLeft = 2, kBackRight = 3;
constexpr int kFrontRing = 0, kBackRing = 1;  // trainer-box.json: they start front-left and back-left

struct ClosedLoopRun {
  std::vector<TaskEvent> task_events;
  std::vector<std::string> console_problems;  ///< latched faults and limit events
  std::vector<std::string> simulator_refusals;
  int speed_clamped = 0;
  int not_ok = 0;
  double max_theta = 0.0;
  /// Lowest clearance of a carried ring's bottom over the peg tops while it
  /// is not around any peg (m; +inf when never carried).
  double carry_clearance = 1e9;
  /// Per placement: the ring centre's offset from the peg axis when it came to rest.
  std::vector<double> placement_offsets;
  std::array<Eigen::Vector3d, 2> end_tip{};
  std::array<int, 2> end_peg{-1, -1};
  double nearest_peg_surface = 1e9;  ///< m from a tip below a peg's top to that peg's surface
  double nearest_tips = 1e9;         ///< m between the two tips
};

using lapsurgie::test::servo_command;

double horizontal_offset(const sim::Peg& peg, const Eigen::Vector3d& p) {
  return sim::peg_transfer::peg_axis_offset(peg, p);
}

/// Runs `passes` periods of the demo script made for `layout` at the
/// console's loop rate, the simulator closing the loop; one run per pass.
/// The robot side reports DISABLED until `ready_at` (s), as the console's arms
/// stay disabled until its RCM calibration is done; like the console's demo,
/// an engage is requested each time an arm is ready.
std::vector<ClosedLoopRun> run_closed_loop(const TeleopConfig& config, const PegTransferLayout& layout, int passes,
                                           double ready_at = 0.0) {
  const DemoScript demo = make_demo_script(config, layout);
  std::vector<MasterScriptLine> lines;
  for (const std::string& text : demo.lines) {
    auto line = parse_master_script_line(text);
    EXPECT_TRUE(line) << text;
    if (line) lines.push_back(*line);
  }
  const sim::TrainerBox& box = sim::shipped_trainer_box();
  auto created = sim::PatientSimulator::create(box, config.arm(Arm::left).profile, {}, 0.0);
  EXPECT_TRUE(created) << created.error().message;
  sim::PatientSimulator simulator = std::move(created).value();

  TeleopCycle cycle(config);
  cycle.set_robot_operating_state(RobotOperatingState::disabled);
  std::array<bool, 2> requested_in_ready{};
  std::array<MasterSample, 2> hands{};
  Pedals pedals;
  std::vector<ClosedLoopRun> runs(static_cast<std::size_t>(passes));
  const double period = 1.0 / config.loop_rate;
  const int steps_per_pass = static_cast<int>(std::ceil(demo.period / period));
  std::size_t next = 0;
  for (int step = 0; step < passes * steps_per_pass; ++step) {
    const double t = step * period;
    ClosedLoopRun& run = runs[static_cast<std::size_t>(step / steps_per_pass)];
    // The scripted master repeats its lines every period, as in the console.
    if (step % steps_per_pass == 0) next = 0;
    const double t0 = (step / steps_per_pass) * steps_per_pass * period;
    while (next < lines.size() && t0 + lines[next].t <= t) {
      apply_script_line(lines[next++], pedals, hands, cycle);
    }
    if (t >= ready_at) cycle.set_robot_operating_state(RobotOperatingState::enabled);
    for (Arm arm : kArms) {
      MasterSample sample = hands[index_of(arm)];
      sample.t = t;  // the master streams: a fresh sample every cycle
      cycle.on_master_sample(arm, sample);
      cycle.on_measured_state(arm, t, simulator.output(arm).instrument.base_T_ee);
    }
    const CycleResult result = cycle.step(t);
    for (Arm arm : kArms) {
      bool& requested = requested_in_ready[index_of(arm)];
      if (result.arm(arm).state != ArmState::ready) {
        requested = false;
      } else if (!requested) {
        cycle.request_engage(arm, true);
        requested = true;
      }
    }
    for (const Event& event : result.events) {
      if (event.latches || event.name.find("limit") != std::string::npos ||
          event.name.find("clamped") != std::string::npos) {
        run.console_problems.push_back(std::to_string(t) + " s: " + event.name + ": " + event.message);
      }
    }
    for (Arm arm : kArms) {
      const ArmCycle& out = result.arm(arm);
      if (out.inverse_status && *out.inverse_status != kinematics::Status::ok) ++run.not_ok;
      if (out.speed_clamped) ++run.speed_clamped;
      if (!out.published) continue;
      run.max_theta = std::max({run.max_theta, std::abs(out.theta1), std::abs(out.theta2)});
      if (auto why = simulator.submit_servo_cp(arm, servo_command(out.base_T_ee, t))) run.simulator_refusals.push_back(*why);
      sim::JawCommand jaw;
      jaw.t = t;
      jaw.jaw = out.jaw;
      if (auto why = simulator.submit_jaw(arm, jaw)) run.simulator_refusals.push_back(*why);
    }
    simulator.step(t + period);
    for (TaskEvent& event : simulator.take_task_events()) {
      if (event.kind == TaskEventKind::placed) {
        const auto& c = simulator.task().base_T_ring(event.ring).translation();
        run.placement_offsets.push_back(horizontal_offset(box.pegs[static_cast<std::size_t>(event.peg)], c));
      }
      run.task_events.push_back(std::move(event));
    }
    const Eigen::Vector3d left_tip = simulator.output(Arm::left).instrument.base_T_tt.translation();
    const Eigen::Vector3d right_tip = simulator.output(Arm::right).instrument.base_T_tt.translation();
    run.nearest_tips = std::min(run.nearest_tips, (left_tip - right_tip).norm());
    for (const Eigen::Vector3d& tip : {left_tip, right_tip}) {
      for (const sim::Peg& peg : box.pegs) {
        if (tip.z() > sim::peg_transfer::peg_top(peg)) continue;
        run.nearest_peg_surface = std::min(run.nearest_peg_surface, horizontal_offset(peg, tip) - 0.5 * peg.diameter);
      }
    }
    for (std::size_t i = 0; i < simulator.task().ring_count(); ++i) {
      const int ring = static_cast<int>(i);
      if (!simulator.task().holder(ring)) continue;
      const Eigen::Vector3d c = simulator.task().base_T_ring(ring).translation();
      const bool around_a_peg = std::any_of(box.pegs.begin(), box.pegs.end(), [&](const sim::Peg& peg) {
        return horizontal_offset(peg, c) < 0.5 * box.rings[i].outer_diameter + 0.5 * peg.diameter;
      });
      if (around_a_peg) continue;
      const double bottom = sim::peg_transfer::ring_lowest_z(simulator.task().base_T_ring(ring), box.rings[i]);
      run.carry_clearance = std::min(run.carry_clearance, bottom - sim::peg_transfer::peg_top(box.pegs[0]));
    }
    if ((step + 1) % steps_per_pass == 0) {
      for (Arm arm : kArms) run.end_tip[index_of(arm)] = simulator.output(arm).instrument.base_T_tt.translation();
      run.end_peg = {simulator.task().peg_of(kFrontRing), simulator.task().peg_of(kBackRing)};
    }
  }
  return runs;
}

std::string describe(const std::vector<TaskEvent>& events) {
  std::string out;
  for (const TaskEvent& event : events) {
    char head[64];
    std::snprintf(head, sizeof head, "%8.3f s %-8s ", event.t, std::string(sim::key(event.kind)).c_str());
    out += head + event.detail + "\n";
  }
  return out;
}

TEST(DemoProtocol, TheLayoutIsTheShippedTrainerBoxs) {
  const sim::TrainerBox& box = sim::shipped_trainer_box();
  const PegTransferLayout layout = default_peg_transfer_layout();
  ASSERT_EQ(box.pegs.size(), 4u);
  ASSERT_EQ(box.rings.size(), 2u);
  for (std::size_t p = 0; p < 4; ++p) {
    SCOPED_TRACE("peg " + std::to_string(p));
    const sim::Peg& peg = box.pegs[p];
    EXPECT_NEAR(layout.peg_xy[p].x(), peg.base_p_foot.x(), 1e-12);
    EXPECT_NEAR(layout.peg_xy[p].y(), peg.base_p_foot.y(), 1e-12);
    EXPECT_NEAR(layout.peg_top_z, sim::peg_transfer::peg_top(peg), 1e-12);
    // A ring lying at the peg rests on whatever is highest under it: the floor or a straw (the simulator's rule).
    double support = box.floor_z();
    for (const sim::Straw& straw : box.straws) {
      const Eigen::Vector3d c(peg.base_p_foot.x(), peg.base_p_foot.y(), 0.0);
      if (sim::peg_transfer::straw_horizontal_distance(straw.base_p_center, straw.base_axis, straw.length, c) <
          0.5 * (box.rings[0].outer_diameter + straw.diameter)) {
        support = std::max(support, straw.base_p_center.z() + 0.5 * straw.diameter);
      }
    }
    EXPECT_NEAR(layout.ring_rest_z[p], support + 0.5 * box.rings[0].thickness, 1e-9);
  }
  EXPECT_NEAR(layout.rim_radius, sim::peg_transfer::rim_radius(box.rings[0]), 1e-12);
  EXPECT_NEAR(layout.ring_half_thickness, 0.5 * box.rings[0].thickness, 1e-12);
  // The rings start where the protocol picks them up: the two left pegs.
  EXPECT_LT(horizontal_offset(box.pegs[kFrontLeft], box.rings[kFrontRing].base_p_center), 1e-9);
  EXPECT_LT(horizontal_offset(box.pegs[kBackLeft], box.rings[kBackRing].base_p_center), 1e-9);
  EXPECT_NEAR(box.rings[kFrontRing].base_p_center.z(), layout.ring_rest_z[kFrontLeft], 1e-9);
  EXPECT_NEAR(box.rings[kBackRing].base_p_center.z(), layout.ring_rest_z[kBackLeft], 1e-9);
}

/// What one pass must show: both rings over and back with hand-offs, no error.
void expect_the_protocol(const TeleopConfig& config, const ClosedLoopRun& run) {
  const std::string log = describe(run.task_events);
  std::printf("%s", log.c_str());
  SCOPED_TRACE(log);

  for (const TaskEvent& event : run.task_events) {
    EXPECT_NE(event.kind, TaskEventKind::error) << event.detail;
    EXPECT_NE(event.kind, TaskEventKind::dropped) << event.detail;
  }
  // In order: ring, the arm that places it, the peg; each after a hand-off to that arm.
  struct Placement {
    int ring;
    Arm by;
    int peg;
  };
  const std::vector<Placement> expected{{kFrontRing, Arm::right, kFrontRight},
                                        {kBackRing, Arm::right, kBackRight},
                                        {kFrontRing, Arm::left, kFrontLeft},
                                        {kBackRing, Arm::left, kBackLeft}};
  std::vector<const TaskEvent*> placed, handoffs, grasps;
  for (const TaskEvent& event : run.task_events) {
    if (event.kind == TaskEventKind::placed) placed.push_back(&event);
    if (event.kind == TaskEventKind::handoff) handoffs.push_back(&event);
    if (event.kind == TaskEventKind::grasp) grasps.push_back(&event);
  }
  ASSERT_EQ(placed.size(), expected.size()) << "placements";
  ASSERT_EQ(handoffs.size(), expected.size()) << "hand-offs";
  EXPECT_EQ(grasps.size(), 2 * expected.size()) << "one grasp by each arm per ring, no failed or repeated one";
  for (std::size_t k = 0; k < expected.size(); ++k) {
    SCOPED_TRACE("placement " + std::to_string(k));
    EXPECT_EQ(placed[k]->ring, expected[k].ring);
    EXPECT_EQ(placed[k]->peg, expected[k].peg);
    EXPECT_EQ(placed[k]->arm, expected[k].by);
    EXPECT_EQ(handoffs[k]->ring, expected[k].ring);
    EXPECT_EQ(handoffs[k]->arm, expected[k].by) << "the hand-off goes to the arm that places";
    EXPECT_LT(handoffs[k]->t, placed[k]->t);
    if (k > 0) EXPECT_GT(handoffs[k]->t, placed[k - 1]->t) << "one ring at a time";
    ASSERT_LT(k, run.placement_offsets.size());
    EXPECT_LT(run.placement_offsets[k], 0.001) << "the ring centre over the peg axis within 1 mm";
  }
  EXPECT_GE(run.carry_clearance, 0.010) << "a carried ring clears the peg tops by 10 mm";
  EXPECT_GE(run.nearest_peg_surface, 0.004) << "a tip beside a peg keeps clear of it";
  EXPECT_GE(run.nearest_tips, 0.010) << "the tips stay apart";
  EXPECT_LT(run.carry_clearance, 1.0) << "no ring was carried";
  // The cycle ends where it starts, so the demo repeats.
  EXPECT_EQ(run.end_peg[0], kFrontLeft);
  EXPECT_EQ(run.end_peg[1], kBackLeft);
  for (Arm arm : kArms) {
    EXPECT_LT((run.end_tip[index_of(arm)] - config.arm(arm).base_T_tt_neutral.translation()).norm(), 0.5e-3)
        << to_string(arm);
  }

  // The console never had to refuse, limit or clamp anything, and the simulator took every command.
  EXPECT_TRUE(run.console_problems.empty()) << run.console_problems.front();
  EXPECT_TRUE(run.simulator_refusals.empty()) << run.simulator_refusals.front();
  EXPECT_EQ(run.speed_clamped, 0);
  EXPECT_EQ(run.not_ok, 0);
  EXPECT_LT(run.max_theta, config.arm(Arm::left).profile.theta_max);
  std::printf("closed loop: max |theta| %.1f deg, carry clearance %.1f mm, tips %.1f mm apart and %.1f mm from a "
              "peg at the nearest, placements within %.2f mm\n",
              run.max_theta * 180.0 / 3.14159265358979, run.carry_clearance * 1e3, run.nearest_tips * 1e3,
              run.nearest_peg_surface * 1e3,
              run.placement_offsets.empty()
                  ? 0.0
                  : *std::max_element(run.placement_offsets.begin(), run.placement_offsets.end()) * 1e3);
}

TEST(DemoProtocol, OneCycleInTheSimulatorHandsBothRingsOverAndBackWithoutAnError) {
  const TeleopConfig& config = default_config();
  const auto runs = run_closed_loop(config, default_peg_transfer_layout(), 1);
  expect_the_protocol(config, runs[0]);
}

// The script repeats in the console: the second pass starts from where the
// first left the rings and the tips, and does it all again.
TEST(DemoProtocol, TheSecondPassDoesItAgain) {
  const TeleopConfig& config = default_config();
  const auto runs = run_closed_loop(config, default_peg_transfer_layout(), 2);
  SCOPED_TRACE("pass 2");
  expect_the_protocol(config, runs[1]);
}

// The console engages the demo's arms only once its RCM calibration is done,
// a few seconds in: while the hands rest in the lead-in, nothing is lost.
TEST(DemoProtocol, ArmsThatEngageLateInTheLeadInStillDoItAll) {
  const TeleopConfig& config = default_config();
  const double ready_at = kDemoLeadIn - 1.0;
  std::printf("arms ready at %.1f s of the script\n", ready_at);
  const auto runs = run_closed_loop(config, default_peg_transfer_layout(), 1, ready_at);
  expect_the_protocol(config, runs[0]);
}

// The same loop sees a protocol that goes wrong: grasping 7 mm above the
// rings closes the jaws beside their rims (a failed pick-up), and nothing is placed.
TEST(DemoProtocol, AGraspAboveTheRimIsAFailedPickUp) {
  const TeleopConfig& config = default_config();
  PegTransferLayout wrong = default_peg_transfer_layout();
  for (double& z : wrong.ring_rest_z) z += 0.007;
  const auto runs = run_closed_loop(config, wrong, 1);
  int failed_pickups = 0, placed = 0;
  for (const TaskEvent& event : runs[0].task_events) {
    if (event.kind == TaskEventKind::error && event.error == study::ErrorType::failed_pickup) ++failed_pickups;
    if (event.kind == TaskEventKind::placed) ++placed;
  }
  EXPECT_GT(failed_pickups, 0) << describe(runs[0].task_events);
  EXPECT_EQ(placed, 0);
}

}  // namespace
}  // namespace lapsurgie::teleop
