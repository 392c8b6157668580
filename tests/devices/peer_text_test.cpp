// Text a peer sends (frame ids, states, messages) cannot crash a report:
// invalid UTF-8 and control characters are replaced where a message becomes
// a value (devices/src/dds conversions, the robot link), and a report dumps
// whatever reaches it (nlohmann's dump() throws type_error 316 otherwise).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "dds/bridge_conversions.hpp"
#include "dds/conversions.hpp"
#include "dds_test_support.hpp"
#include "lapsurgie/devices/dds/patient_side_link.hpp"
#include "lapsurgie/devices/dds/robot_link.hpp"
#include "lapsurgie/common/sanitize_text.hpp"
#include "lapsurgie/devices/session_report.hpp"

namespace lapsurgie::devices::dds {
namespace {

using testing::Locked;
using testing::settings_for;
using testing::wait_until;

// A stray byte, a truncated sequence, an overlong '/', a newline and ESC.
const std::string kHostile = "base\xFF\xC3\xC0\xAF\n\x1B[31m";

void expect_dumpable(const std::string& text) {
  const nlohmann::json value = {{"text", text}};
  EXPECT_NO_THROW((void)value.dump()) << "not valid UTF-8: " << nlohmann::json(text).dump(-1, ' ', true,
                                                                   nlohmann::json::error_handler_t::replace);
  EXPECT_EQ(text.find('\n'), std::string::npos);
  EXPECT_EQ(text.find('\x1B'), std::string::npos);
}

TEST(PeerText, AFrameIdIsSanitisedAndStillRefusedWhenWrong) {
  geometry_msgs::msg::PoseStamped msg;
  msg.header().frame_id(kHostile);
  msg.pose().orientation().w(1.0);
  const ReceivedPose pose = to_received_pose(msg);
  expect_dumpable(pose.frame_id);
  const auto problem = pose.problem("base");
  ASSERT_TRUE(problem) << "a frame id that is not 'base' is refused, sanitised or not";
  expect_dumpable(*problem);

  msg.header().frame_id("base");
  EXPECT_EQ(to_received_pose(msg).frame_id, "base") << "valid text is unchanged";
  EXPECT_FALSE(to_received_pose(msg).problem("base"));
}

TEST(PeerText, ConsoleAndBridgeStateTextIsSanitised) {
  lapsurgie_msgs::msg::ConsoleState console;
  console.robot_state(kHostile);
  console.status_text(std::string(100'000, 'x') + "\xFF");
  const auto view = to_console_state_view(console);
  ASSERT_TRUE(view) << view.error().message;
  expect_dumpable(view->robot_state);
  expect_dumpable(view->status_text);
  EXPECT_LE(view->status_text.size(), kPeerTextMaxBytes + 3) << "bounded";
  lapsurgie_msgs::msg::ArmStatus arm;
  arm.arm(kHostile);
  console.arms().push_back(arm);
  const auto refused = to_console_state_view(console);
  ASSERT_FALSE(refused);
  expect_dumpable(refused.error().message);

  lapsurgie_msgs::msg::BridgeState bridge;
  bridge.phase(kHostile);
  const auto bad_phase = to_bridge_state_view(bridge);
  ASSERT_FALSE(bad_phase);
  expect_dumpable(bad_phase.error().message);

  bridge.phase("active");
  bridge.robot_variant(kHostile);
  lapsurgie_msgs::msg::BridgeArmState state;
  state.arm("left");
  state.mode("holding");
  state.hold_cause("none");
  state.message(kHostile);
  state.joint_names({kHostile});
  state.q_commanded({0.0});
  state.q_measured({0.0});
  state.lower({-1.0});
  state.upper({1.0});
  bridge.arms().push_back(state);
  const auto accepted = to_bridge_state_view(bridge);
  if (!accepted) {
    expect_dumpable(accepted.error().message);  // e.g. an unknown hold cause: still printable
  } else {
    expect_dumpable(accepted->robot_variant);
    expect_dumpable(accepted->arms[0].message);
    expect_dumpable(accepted->arms[0].joint_names.at(0));
  }
  lapsurgie_msgs::msg::BridgeArmState bad_mode = state;
  bad_mode.mode(kHostile);
  bridge.arms() = {bad_mode};
  const auto refused_mode = to_bridge_state_view(bridge);
  ASSERT_FALSE(refused_mode);
  expect_dumpable(refused_mode.error().message);
}

// Over real DDS: an operating state of invalid UTF-8 is rejected, and the
// rejection (which quotes it) goes into a session report that dumps.
TEST(PeerText, AnInvalidOperatingStateIsRejectedAndItsReportDumps) {
  const DdsSettings settings = settings_for(26);
  Locked<std::vector<std::string>> problems;
  RobotLinkCallbacks callbacks;
  callbacks.on_rejected = [&](const std::string&, const std::string& problem) {
    problems.with([&](auto& all) { all.push_back(problem); });
  };
  auto link = RobotLink::create(settings, callbacks);
  ASSERT_TRUE(link) << link.error().message;
  auto patient = PatientSideLink::create(settings, {});
  ASSERT_TRUE(patient) << patient.error().message;
  RobotOperatingReport hostile;
  hostile.state_text = "ENABLED\xFF\n";
  ASSERT_TRUE(wait_until([&] {
    (*patient)->publish_operating_state(hostile);
    return !problems.get().empty();
  }));
  const std::string problem = problems.get().front();
  expect_dumpable(problem);
  EXPECT_NE(problem.find("ENABLED"), std::string::npos) << problem;

  SessionReport report;
  report.rejected.push_back(problem);
  report.rejected.push_back("unsanitised \xFF\xFE");  // the report's own last line of defence
  std::string json_text;
  ASSERT_NO_THROW(json_text = devices::to_json(report));
  nlohmann::json parsed;
  EXPECT_NO_THROW(parsed = nlohmann::json::parse(json_text)) << "the report is valid JSON (and UTF-8)";
  EXPECT_EQ(parsed["dds"]["rejected"].size(), 2u) << json_text;
}

}  // namespace
}  // namespace lapsurgie::devices::dds
