// The journal's part of a replay's set-up (docs/recording.md "Journal"):
// the configuration in use and the calibrations, and the refusals.
#include <gtest/gtest.h>

#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/shipped_config.hpp"
#include "lapsurgie/tools/bag_replay.hpp"

namespace lapsurgie::tools {
namespace {

using recording::JournalEntry;
using recording::JournalKind;

JournalEntry config_entry(const std::string& text) {
  JournalEntry entry;
  entry.wall_ns = 1000;
  entry.kind = JournalKind::config;
  entry.name = "config_in_use";
  entry.detail = {{"source", "shipped"}, {"base_dir", ""}, {"text", text}, {"loop_rate_hz", 750.0},
                  {"video_hold_after_s", 0.3}};
  return entry;
}

JournalEntry rcm_entry(const std::string& arm, double x, bool before_start, double loop_t = -1.0) {
  JournalEntry entry;
  entry.wall_ns = 2000;
  entry.loop_t = loop_t;
  entry.kind = JournalKind::calibration;
  entry.arm = arm;
  entry.name = "rcm_calibration";
  entry.detail = {{"valid", true}, {"base_p_rcm", {x, 0.1, 0.2}}, {"reason", ""}, {"expired", false},
                  {"before_start", before_start}};
  return entry;
}

std::string shipped_with_scale(double scale) {
  nlohmann::json document = nlohmann::json::parse(teleop::shipped_config_json());
  document["scale"] = scale;
  return document.dump();
}

TEST(BagReplayJournal, ReadsTheConfigurationRateVideoHoldAndCalibrations) {
  JournalEntry cam;
  cam.kind = JournalKind::calibration;
  cam.name = "base_T_cam";
  cam.detail = {{"position", {0.1, 0.2, 0.3}}, {"quaternion_xyzw", {0.0, 0.0, 0.0, 1.0}}, {"before_start", true}};
  const std::vector<JournalEntry> journal{config_entry(shipped_with_scale(0.35)), rcm_entry("left", 0.01, true),
                                          cam, rcm_entry("right", 0.02, false, 12.5)};
  const auto setup = setup_from_journal(journal, std::nullopt);
  ASSERT_TRUE(setup) << setup.error().message;
  EXPECT_DOUBLE_EQ(setup->config.scale, 0.35);
  EXPECT_DOUBLE_EQ(setup->config.loop_rate, 750.0);
  ASSERT_TRUE(setup->video_hold_after.has_value());
  EXPECT_DOUBLE_EQ(*setup->video_hold_after, 0.3);
  ASSERT_TRUE(setup->rcm_before_start[0].has_value());
  EXPECT_FALSE(setup->rcm_before_start[1].has_value());
  EXPECT_DOUBLE_EQ(setup->rcm_before_start[0]->base_p_rcm.x(), 0.01);
  ASSERT_EQ(setup->rcm_changes.size(), 1u);
  EXPECT_EQ(setup->rcm_changes[0].arm, teleop::Arm::right);
  EXPECT_DOUBLE_EQ(setup->rcm_changes[0].loop_t, 12.5);
  ASSERT_TRUE(setup->base_T_cam_before_start.has_value());
  EXPECT_DOUBLE_EQ(setup->base_T_cam_before_start->translation().z(), 0.3);
}

TEST(BagReplayJournal, AGivenConfigurationReplacesTheJournalsButNotItsRate) {
  teleop::TeleopConfig other = teleop::default_config();
  other.scale = 0.5;
  const auto setup = setup_from_journal({config_entry(shipped_with_scale(0.35))}, other);
  ASSERT_TRUE(setup) << setup.error().message;
  EXPECT_DOUBLE_EQ(setup->config.scale, 0.5);
  EXPECT_DOUBLE_EQ(setup->config.loop_rate, 750.0);
}

TEST(BagReplayJournal, VideoHoldNullMeansSupervisionOff) {
  JournalEntry entry = config_entry(std::string(teleop::shipped_config_json()));
  entry.detail["video_hold_after_s"] = nullptr;
  const auto setup = setup_from_journal({entry}, std::nullopt);
  ASSERT_TRUE(setup) << setup.error().message;
  EXPECT_FALSE(setup->video_hold_after.has_value());
}

TEST(BagReplayJournal, RefusesWhatCannotBeReplayed) {
  const auto none = setup_from_journal({rcm_entry("left", 0.0, true)}, std::nullopt);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("config_in_use"), std::string::npos) << none.error().message;

  const auto bad_text = setup_from_journal({config_entry("{\"scale\": 0.2}")}, std::nullopt);
  ASSERT_FALSE(bad_text);
  EXPECT_NE(bad_text.error().message.find("config_in_use"), std::string::npos) << bad_text.error().message;

  JournalEntry bad_rcm = rcm_entry("middle", 0.0, false);
  const auto bad_arm = setup_from_journal({config_entry(std::string(teleop::shipped_config_json())), bad_rcm},
                                          std::nullopt);
  ASSERT_FALSE(bad_arm);
  EXPECT_NE(bad_arm.error().message.find("middle"), std::string::npos) << bad_arm.error().message;

  JournalEntry short_rcm = rcm_entry("left", 0.0, false);
  short_rcm.detail["base_p_rcm"] = {0.0, 1.0};
  const auto bad_port = setup_from_journal({config_entry(std::string(teleop::shipped_config_json())), short_rcm},
                                           std::nullopt);
  ASSERT_FALSE(bad_port);
  EXPECT_NE(bad_port.error().message.find("base_p_rcm"), std::string::npos) << bad_port.error().message;
}

}  // namespace
}  // namespace lapsurgie::tools
