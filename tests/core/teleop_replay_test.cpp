// lapsurgie-replay's session on the shipped master recordings
// (tests/fixtures/replay, made by make_fixtures.py): clutching, scaling,
// faults and speed limits, checked on the cycles it prints.
#include "core_test_paths.hpp"
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lapsurgie/io/pose_json.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/tools/replay_session.hpp"

namespace lapsurgie::tools {
namespace {

using nlohmann::json;

std::vector<json> replay(const std::string& fixture) {
  std::vector<json> cycles;
  ReplaySession session(teleop::default_config(),
                        [&](const std::string& line) { cycles.push_back(json::parse(line)); });
  std::ifstream in(std::string(LAPSURGIE_REPLAY_FIXTURES) + "/" + fixture);
  EXPECT_TRUE(in) << fixture;
  std::string line;
  while (std::getline(in, line)) session.feed(line);
  session.finish();
  return cycles;
}

std::vector<json> of_arm(const std::vector<json>& cycles, const std::string& arm) {
  std::vector<json> out;
  for (const json& c : cycles) {
    EXPECT_FALSE(c.contains("status")) << "no input line may be invalid: " << c.dump();
    if (c.value("arm", "") == arm) out.push_back(c);
  }
  return out;
}

Eigen::Vector3d tip_position(const json& cycle) { return io::read_pose(cycle, "tip")->translation(); }

bool has_event(const json& cycle, const std::string& name) {
  for (const json& e : cycle.at("events")) {
    if (e == name) return true;
  }
  return false;
}

// The published tip moves by scale × base_R_cam · view_R_master · master displacement.
Eigen::Vector3d expected_tip_motion(const Eigen::Vector3d& master_displacement) {
  const teleop::TeleopConfig& config = teleop::default_config();
  return config.scale * config.base_T_cam.linear() * config.view_R_master * master_displacement;
}

TEST(TeleopReplay, EngageMoveClutchAndReleaseFollowTheScaledMaster) {
  const auto left = of_arm(replay("engage_move_clutch.jsonl"), "left");
  const auto right = of_arm(replay("engage_move_clutch.jsonl"), "right");
  ASSERT_EQ(left.size(), right.size());
  ASSERT_GT(left.size(), 700u);

  std::optional<Eigen::Vector3d> engaged_tip;
  std::optional<Eigen::Vector3d> previous_tip;
  std::string previous_state;
  int clutch_edges = 0;
  for (const json& c : left) {
    const double t = c.at("t");
    const std::string state = c.at("state");
    if (t < 0.099) EXPECT_NE(state, "engaged") << t;
    if (t > 0.11 && t < 0.69) EXPECT_EQ(state, "engaged") << t;
    if (t > 0.71 && t < 0.89) EXPECT_EQ(state, "clutched") << t;
    if (t > 0.91) EXPECT_EQ(state, "engaged") << t;
    EXPECT_FALSE(has_event(c, "master_jump") || has_event(c, "master_stale")) << c.dump();
    if (c.at("published")) {
      const Eigen::Vector3d tip = tip_position(c);
      if (!engaged_tip) engaged_tip = tip;
      if (state == "clutched" && previous_state == "clutched") {
        EXPECT_LT((tip - *previous_tip).norm(), 1e-12) << "the target moved while clutched at " << t;
      }
      if (!previous_state.empty() && previous_state != state &&
          (state == "clutched" || previous_state == "clutched")) {
        ++clutch_edges;
        EXPECT_LT((tip - *previous_tip).norm(), 1e-12) << "clutch edge moved the target at " << t;
      }
      if (c.contains("ik_status")) EXPECT_EQ(c.at("ik_status"), "ok") << t;
      previous_tip = tip;
    }
    previous_state = state;
  }
  EXPECT_EQ(clutch_edges, 2);
  ASSERT_TRUE(engaged_tip && previous_tip);
  // Engaged travel: +20 mm, then (after the clutched −20 mm) +10 mm.
  const Eigen::Vector3d expected = expected_tip_motion({0.030, 0.0, 0.0});
  EXPECT_LT((*previous_tip - *engaged_tip - expected).norm(), 1e-6)
      << "moved " << (*previous_tip - *engaged_tip).transpose() << ", expected " << expected.transpose();
  for (const json& c : right) {
    EXPECT_EQ(c.at("published"), false);
    EXPECT_NE(c.at("state"), "engaged");
  }
}

TEST(TeleopReplay, FaultsLatchUntilAcknowledgedAndStaleOnlyDisengages) {
  const auto left = of_arm(replay("faults.jsonl"), "left");
  bool jump = false, stale = false, link_lost = false, reengaged_after_ack = false;
  for (const json& c : left) {
    const double t = c.at("t");
    const std::string state = c.at("state");
    if (has_event(c, "master_jump")) jump = true;
    if (has_event(c, "master_stale")) stale = true;
    if (has_event(c, "robot_link_lost")) link_lost = true;
    if (jump && t < 0.499) EXPECT_EQ(state, "fault") << "a jump latches until acknowledged, t " << t;
    if (t > 0.502 && t < 0.599) EXPECT_EQ(state, "ready") << "acknowledged after the cause cleared, t " << t;
    if (t > 0.61 && t < 0.69) {
      EXPECT_EQ(state, "engaged") << t;
      reengaged_after_ack = true;
    }
    if (stale && t < 0.79) EXPECT_EQ(state, "ready") << "stale disengages without a fault, t " << t;
    if (link_lost) EXPECT_EQ(state, "fault") << t;
    if (state == "fault") EXPECT_EQ(c.at("published"), false) << t;
  }
  EXPECT_TRUE(jump);
  EXPECT_TRUE(stale);
  EXPECT_TRUE(link_lost);
  EXPECT_TRUE(reengaged_after_ack);
}

TEST(TeleopReplay, FastMotionIsClampedToTheSpeedLimitNeverStepped) {
  const auto right = of_arm(replay("fast_motion.jsonl"), "right");
  const teleop::TeleopConfig& config = teleop::default_config();
  const double max_step = config.limits.tip_speed / config.loop_rate;
  std::optional<Eigen::Vector3d> first, previous;
  bool clamped_event = false;
  for (const json& c : right) {
    if (has_event(c, "tip_speed_clamped")) clamped_event = true;
    if (!c.at("published")) continue;
    const Eigen::Vector3d tip = tip_position(c);
    if (!first) first = tip;
    if (previous) EXPECT_LE((tip - *previous).norm(), max_step * (1 + 1e-9)) << c.at("t");
    previous = tip;
  }
  EXPECT_TRUE(clamped_event);
  ASSERT_TRUE(first && previous);
  // The limit delays the motion but the tip arrives where the scaled master says.
  EXPECT_LT((*previous - *first - expected_tip_motion({0.100, 0.0, 0.0})).norm(), 1e-6);
}

TEST(TeleopReplay, BadLinesAreReportedAndTheReplayGoesOn) {
  std::vector<json> out;
  ReplaySession session(teleop::default_config(), [&](const std::string& l) { out.push_back(json::parse(l)); });
  session.feed("not json");
  session.feed(R"({"arm":"left"})");
  session.feed(R"({"t":0,"arm":"middle"})");
  session.feed(R"({"t":0,"pose":{"p":[0,0,0],"q":[0,0,0,1]}})");
  session.feed(R"({"t":0,"operator_present":"yes"})");
  session.feed(R"({"t":0,"operator_present":true})");
  session.feed(R"({"t":0.01,"arm":"left"})");
  session.finish();
  int invalid = 0;
  for (const json& line : out) {
    if (line.value("status", "") == "invalid") {
      ++invalid;
      EXPECT_FALSE(line.at("error").get<std::string>().empty());
    }
  }
  EXPECT_EQ(invalid, 5);
  EXPECT_GE(out.size() - 5, 2u * 5u) << "cycles ran between t = 0 and 0.01 s at 500 Hz";
}

// Absurd times answer "invalid" at once: no cycles are stepped for them, and
// the replay goes on from the last good line.
TEST(TeleopReplay, AbsurdTimesAreInvalidAndStepNoCycles) {
  std::vector<json> out;
  ReplaySession session(teleop::default_config(), [&](const std::string& l) { out.push_back(json::parse(l)); });
  const auto errors_of = [&](const std::string& line) {
    const std::size_t before = out.size();
    session.feed(line);
    std::vector<std::string> errors;
    for (std::size_t k = before; k < out.size(); ++k) {
      if (out[k].value("status", "") == "invalid") errors.push_back(out[k].at("error").get<std::string>());
    }
    return errors;
  };
  const auto refused_with = [&](const std::string& line, const std::string& rule) {
    const std::size_t before = out.size();
    const auto errors = errors_of(line);
    EXPECT_EQ(out.size() - before, 1u) << line << ": one invalid line, no cycles";
    ASSERT_EQ(errors.size(), 1u) << line;
    EXPECT_NE(errors[0].find("key 't'"), std::string::npos) << errors[0];
    EXPECT_NE(errors[0].find(rule), std::string::npos) << errors[0];
  };
  refused_with(R"({"t":1e20,"operator_present":true})", "outside [0, 1e+06] s");
  refused_with(R"({"t":-1,"operator_present":true})", "outside");
  const auto overflow = errors_of(R"({"t":1e400,"operator_present":true})");  // nlohmann: not a number
  EXPECT_EQ(overflow.size(), 1u);
  EXPECT_TRUE(errors_of(R"({"t":10,"operator_present":true})").empty());
  refused_with(R"({"t":9.5,"operator_present":true})", "earlier than the previous line");
  refused_with(R"({"t":71,"operator_present":true})", "more than the 60 s");
  refused_with(R"({"t":1e6,"operator_present":true})", "more than the 60 s");
  const std::size_t cycles_before = session.cycles();
  EXPECT_TRUE(errors_of(R"({"t":70,"operator_present":true})").empty()) << "60 s is still accepted";
  EXPECT_EQ(session.cycles() - cycles_before, 30'000u) << "60 s at 500 Hz";
  EXPECT_TRUE(errors_of(R"({"t":70,"operator_present":false})").empty()) << "the same time again is in order";
}

TEST(TeleopReplay, AShorterMaximumGapIsTheLimitAndStepsAtMostItsCycles) {
  std::vector<json> out;
  ReplaySession session(
      teleop::default_config(), [&](const std::string& l) { out.push_back(json::parse(l)); }, 0.1);
  session.feed(R"({"t":0,"operator_present":true})");
  session.feed(R"({"t":0.1,"operator_present":true})");
  EXPECT_EQ(session.cycles(), 50u) << "0.1 s at 500 Hz is stepped";
  session.feed(R"({"t":0.2001,"operator_present":true})");
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.back().value("status", ""), "invalid");
  EXPECT_NE(out.back().value("error", "").find("more than the 0.1 s"), std::string::npos) << out.back().dump();
  EXPECT_EQ(session.cycles(), 50u) << "a refused line steps no cycles";
}

}  // namespace
}  // namespace lapsurgie::tools
