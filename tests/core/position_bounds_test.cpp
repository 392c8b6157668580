// Positions in the files a person edits or a tool writes have plausible
// bounds: a port 20 m away (metres for millimetres, a stray digit) is refused
// with the file, the key and the rule, in every loader that reads one.
#include "core_test_paths.hpp"
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "calibration_files_fixtures.hpp"
#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/sim/shipped_trainer_box.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/shipped_config.hpp"

namespace lapsurgie {
namespace {

using nlohmann::json;

std::string shipped_file(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void expect_refused(const Error& error, const std::string& file, const std::string& key, const std::string& rule) {
  EXPECT_NE(error.message.find(file + ": "), std::string::npos) << error.message;
  EXPECT_NE(error.message.find("key '" + key + "'"), std::string::npos) << error.message;
  EXPECT_NE(error.message.find(rule), std::string::npos) << error.message;
}

TEST(PositionBounds, TrainerBoxRefusesAPortTwentyMetresAway) {
  const json shipped = json::parse(sim::shipped_trainer_box_json());
  ASSERT_TRUE(sim::parse_trainer_box(shipped.dump(), "box.json"));
  json far = shipped;
  far["ports"]["left"] = {20.0, 0.0, 0.0};
  const auto refused = sim::parse_trainer_box(far.dump(), "box.json");
  ASSERT_FALSE(refused);
  expect_refused(refused.error(), "box.json", "ports.left", "each coordinate must be within ±2 m of the robot base");
  EXPECT_NE(refused.error().message.find("got [20, 0, 0]"), std::string::npos) << refused.error().message;

  far = shipped;
  far["base_T_cam"]["p"] = {0.0, -2.5, 0.0};
  const auto camera = sim::parse_trainer_box(far.dump(), "box.json");
  ASSERT_FALSE(camera);
  expect_refused(camera.error(), "box.json", "base_T_cam.p", "within ±2 m");
  far = shipped;
  far["pegs"][0]["base"] = {0.0, 0.0, 1e9};
  EXPECT_FALSE(sim::parse_trainer_box(far.dump(), "box.json"));
}

TEST(PositionBounds, RcmAndRegistrationFilesRefuseFarPositionsInMillimetres) {
  const json good = json::parse(calibration::rcm_to_json(calibration::calibration_fixtures::sample_rcm()));
  ASSERT_TRUE(calibration::parse_rcm_file(good.dump(), "rcm.json"));
  json far = good;
  far["rcm_mm"]["left"] = {20000.0, 0.0, 0.0};
  const auto refused = calibration::parse_rcm_file(far.dump(), "rcm.json");
  ASSERT_FALSE(refused);
  expect_refused(refused.error(), "rcm.json", "rcm_mm.left",
                 "each coordinate must be within ±2000 mm of the robot base (got [20000, 0, 0])");
  far = good;
  far["base_T_board"]["p_mm"] = {0.0, 0.0, -2001.0};
  const auto board = calibration::parse_rcm_file(far.dump(), "rcm.json");
  ASSERT_FALSE(board);
  expect_refused(board.error(), "rcm.json", "base_T_board.p_mm", "±2000 mm");

  const json registration =
      json::parse(calibration::registration_to_json(calibration::calibration_fixtures::sample_registration()));
  ASSERT_TRUE(calibration::parse_registration_file(registration.dump(), "registration.json"));
  far = registration;
  far["gripper_T_target"]["p_mm"] = {600.0, 0.0, 0.0};
  const auto target = calibration::parse_registration_file(far.dump(), "registration.json");
  ASSERT_FALSE(target);
  expect_refused(target.error(), "registration.json", "gripper_T_target.p_mm", "±500 mm of the gripper");
}

TEST(PositionBounds, TrainerBoardRefusesAPortOffTheBoard) {
  const json shipped = json::parse(shipped_file(std::string(LAPSURGIE_CALIBRATION_RESOURCES) + "/trainer-board.json"));
  ASSERT_TRUE(calibration::parse_trainer_board(shipped.dump(), "board.json"));
  json far = shipped;
  far["ports_mm"]["right"] = {0.0, -60000.0, 0.0};
  const auto refused = calibration::parse_trainer_board(far.dump(), "board.json");
  ASSERT_FALSE(refused);
  expect_refused(refused.error(), "board.json", "ports_mm.right", "±1000 mm of the board");
}

TEST(PositionBounds, InstrumentProfileRefusesMillimetresAsMetres) {
  const json shipped = json::parse(shipped_file(LAPSURGIE_SHIPPED_PROFILE_FILE));
  ASSERT_TRUE(kinematics::parse_profile(shipped.dump(), "tool.json"));
  json far = shipped;
  far["l1"] = 400.0;
  auto refused = kinematics::parse_profile(far.dump(), "tool.json");
  ASSERT_FALSE(refused);
  expect_refused(refused.error(), "tool.json", "l1", "at most 1");
  far = shipped;
  far["l12"] = 50.0;
  far["l1"] = 0.4;
  refused = kinematics::parse_profile(far.dump(), "tool.json");
  ASSERT_FALSE(refused);
  expect_refused(refused.error(), "tool.json", "l12", "at most 0.5");
  far = shipped;
  far["t_offset"] = {0.0, 0.0, -40.0};
  refused = kinematics::parse_profile(far.dump(), "tool.json");
  ASSERT_FALSE(refused);
  expect_refused(refused.error(), "tool.json", "t_offset", "within ±0.5 m of handle 1");
}

TEST(PositionBounds, ConsoleConfigurationRefusesAFarCalibrationCamera) {
  json config = json::parse(teleop::shipped_config_json());
  ASSERT_TRUE(config.contains("calibration"));
  config["calibration"]["calibration_camera"]["base_T_cam"]["p"] = {0.1, 0.0, 40.0};
  const auto refused = teleop::parse_config(config.dump(), "console.json", ".");
  ASSERT_FALSE(refused);
  expect_refused(refused.error(), "console.json", "calibration.calibration_camera.base_T_cam.p",
                 "within ±2 m of the robot base");
}

}  // namespace
}  // namespace lapsurgie
