// The embedded demo's master cycle, run through the console's own cycle
// with a robot that follows every command: both arms engage, clutch and
// carry on without a single fault, θ stays inside the instrument's limit,
// and each pass ends with both tips back at neutral, so it can repeat. The
// hands stay within the master's reach, and their engaged travel follows
// the scale. (The rings themselves: teleop_demo_protocol_test.cpp.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/demo_script.hpp"
#include "lapsurgie/teleop/master_script.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"
#include "demo_script_lines.hpp"
#include "lapsurgie/teleop/telemetry.hpp"

namespace lapsurgie::teleop {
namespace {

struct PassSummary {
  std::map<ArmState, int> cycles_in_state[2];
  std::vector<std::string> fault_events;
  double max_theta = 0.0;
  int not_ok = 0;
  int speed_clamped = 0;
  Eigen::Isometry3d end_tip[2];
};

// Drives the cycle through `passes` repetitions of the script at the loop
// rate; the robot's measured wrist is the last command.
std::vector<PassSummary> run_demo(const TeleopConfig& config, int passes) {
  const DemoScript demo = make_demo_script(config);
  std::vector<MasterScriptLine> lines;
  for (const std::string& text : demo.lines) {
    auto line = parse_master_script_line(text);
    EXPECT_TRUE(line) << text << ": " << (line ? "" : line.error().message);
    if (line) lines.push_back(*line);
  }
  TeleopCycle cycle(config);
  cycle.set_robot_operating_state(RobotOperatingState::enabled);
  std::array<std::optional<Eigen::Isometry3d>, 2> measured;
  std::array<MasterSample, 2> hands{};
  Pedals pedals;
  std::vector<PassSummary> summaries(passes);
  const double period = 1.0 / config.loop_rate;
  for (int pass = 0; pass < passes; ++pass) {
    std::size_t next = 0;
    const double t0 = pass * demo.period;
    for (double t = t0; t < t0 + demo.period; t += period) {
      while (next < lines.size() && t0 + lines[next].t <= t) {
        apply_script_line(lines[next++], pedals, hands, cycle);
      }
      for (Arm arm : kArms) {
        MasterSample sample = hands[index_of(arm)];
        sample.t = t;  // the master streams: a fresh sample every cycle
        cycle.on_master_sample(arm, sample);
        cycle.on_measured_state(arm, t, measured[index_of(arm)]);
      }
      const CycleResult result = cycle.step(t);
      PassSummary& summary = summaries[pass];
      for (const Event& event : result.events) {
        if (event.latches || event.name.find("limit") != std::string::npos) {
          summary.fault_events.push_back(event.name + ": " + event.message);
        }
      }
      for (Arm arm : kArms) {
        const ArmCycle& out = result.arm(arm);
        ++summary.cycles_in_state[index_of(arm)][out.state];
        if (out.published) {
          measured[index_of(arm)] = out.base_T_ee;
          summary.max_theta = std::max({summary.max_theta, std::abs(out.theta1), std::abs(out.theta2)});
        }
        if (out.inverse_status && *out.inverse_status != kinematics::Status::ok) ++summary.not_ok;
        if (out.speed_clamped) ++summary.speed_clamped;
        summary.end_tip[index_of(arm)] = cycle.tip_target(arm);
      }
    }
  }
  return summaries;
}

TEST(TeleopDemoScript, LinesParseAndTheCycleClosesInMasterSpace) {
  const TeleopConfig& config = default_config();
  const DemoScript demo = make_demo_script(config);
  ASSERT_GT(demo.lines.size(), 100u);
  std::array<std::optional<Eigen::Isometry3d>, 2> first, last;
  double previous_t = 0.0;
  for (const std::string& text : demo.lines) {
    auto line = parse_master_script_line(text);
    ASSERT_TRUE(line) << text;
    EXPECT_GE(line->t, previous_t) << text;
    previous_t = line->t;
    if (line->arm && line->pose) {
      auto& pose = last[index_of(*line->arm)];
      if (pose) {
        EXPECT_LT((line->pose->translation() - pose->translation()).norm(), 0.010)
            << "a master step the supervisor would call a jump: " << text;
      }
      if (!first[index_of(*line->arm)]) first[index_of(*line->arm)] = *line->pose;
      pose = *line->pose;
    }
  }
  EXPECT_LE(previous_t, demo.period);
  // A short headless run of the console (16 s, engaging after a few seconds
  // of RCM calibration) must see a whole clutch.
  double first_press = -1.0, first_release = -1.0;
  for (const std::string& text : demo.lines) {
    auto line = parse_master_script_line(text);
    if (!line || !line->clutch) continue;
    if (*line->clutch && first_press < 0.0) first_press = line->t;
    if (!*line->clutch && first_press >= 0.0 && first_release < 0.0) first_release = line->t;
  }
  std::printf("demo: period %.1f s, first clutch %.1f-%.1f s\n", demo.period, first_press, first_release);
  EXPECT_GE(first_press, kDemoLeadIn) << "the hands rest until the arms have engaged";
  EXPECT_LT(first_release, kDemoLeadIn + 3.0);
  for (Arm arm : kArms) {
    ASSERT_TRUE(first[index_of(arm)] && last[index_of(arm)]);
    EXPECT_TRUE(first[index_of(arm)]->isApprox(*last[index_of(arm)], 1e-6)) << to_string(arm);
  }
}

TEST(TeleopDemoScript, BothArmsEngageClutchAndReturnToNeutralEveryPass) {
  TeleopConfig config = default_config();
  config.loop_rate = 1000.0;  // the fastest loop sees the smallest steps, so the largest speeds
  const auto passes = run_demo(config, 2);
  for (std::size_t pass = 0; pass < passes.size(); ++pass) {
    const PassSummary& summary = passes[pass];
    SCOPED_TRACE("pass " + std::to_string(pass));
    EXPECT_TRUE(summary.fault_events.empty()) << summary.fault_events.front();
    EXPECT_EQ(summary.not_ok, 0);
    EXPECT_EQ(summary.speed_clamped, 0) << "the script moves faster than the tip speed limit somewhere";
    EXPECT_LT(summary.max_theta, config.arm(Arm::left).profile.theta_max);
    std::printf("demo pass %zu: max |theta| %.1f deg\n", pass, summary.max_theta * 180.0 / 3.14159265358979);
    for (Arm arm : kArms) {
      const auto& states = summary.cycles_in_state[index_of(arm)];
      EXPECT_GT(states.count(ArmState::engaged) ? states.at(ArmState::engaged) : 0, 0) << to_string(arm);
      EXPECT_GT(states.count(ArmState::clutched) ? states.at(ArmState::clutched) : 0, 0) << to_string(arm);
      EXPECT_EQ(states.count(ArmState::fault), 0u) << to_string(arm);
      const Eigen::Isometry3d& neutral = config.arm(arm).base_T_tt_neutral;
      EXPECT_LT((summary.end_tip[index_of(arm)].translation() - neutral.translation()).norm(), 1e-4)
          << to_string(arm);
      EXPECT_TRUE(summary.end_tip[index_of(arm)].linear().isApprox(neutral.linear(), 1e-4)) << to_string(arm);
    }
  }
}

/// Per arm: the hand's path length while the clutch is up (m of master),
/// and its largest distance from its start along a view axis.
struct HandTravel {
  std::array<double, 2> engaged{};
  std::array<double, 2> reach{};
};

HandTravel hand_travel(const TeleopConfig& config) {
  HandTravel out;
  const auto start = demo_hand_start(config);
  std::array<std::optional<Eigen::Vector3d>, 2> last;
  bool clutch = false;
  for (const std::string& text : make_demo_script(config).lines) {
    auto line = parse_master_script_line(text);
    if (!line) continue;
    if (line->clutch) clutch = *line->clutch;
    if (!line->arm || !line->pose) continue;
    const std::size_t i = index_of(*line->arm);
    const Eigen::Vector3d p = line->pose->translation();
    const Eigen::Vector3d view_from_start = config.view_R_master * (p - start[i].translation());
    out.reach[i] = std::max(out.reach[i], view_from_start.cwiseAbs().maxCoeff());
    if (last[i] && !clutch) out.engaged[i] += (p - *last[i]).norm();
    last[i] = p;
  }
  return out;
}

TEST(TeleopDemoScript, HandsStayWithinTheMastersReachAndTheirTravelFollowsTheScale) {
  TeleopConfig config = default_config();
  const HandTravel at_default = hand_travel(config);
  config.scale = 2.0 * config.scale;
  const HandTravel doubled = hand_travel(config);
  for (Arm arm : kArms) {
    const std::size_t i = index_of(arm);
    SCOPED_TRACE(std::string(to_string(arm)));
    EXPECT_LE(at_default.reach[i], kDemoMasterReach + 1e-6);
    EXPECT_GT(at_default.reach[i], 0.5 * kDemoMasterReach) << "the hands use their reach";
    EXPECT_LE(doubled.reach[i], kDemoMasterReach + 1e-6);
    EXPECT_GT(at_default.engaged[i], 0.5) << "m of master for a whole protocol";
    // The same tip path: twice the scale, half the hand's engaged travel.
    EXPECT_NEAR(doubled.engaged[i], at_default.engaged[i] / 2.0, 1e-3 * at_default.engaged[i]);
  }
}

}  // namespace
}  // namespace lapsurgie::teleop
