// The configuration's "calibration" section: the shipped values, refusals
// naming the key and the rule, and the loop's view of a judged directory.
#include "core_test_paths.hpp"
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "lapsurgie/calibration/calibration_config.hpp"
#include "lapsurgie/sim/shipped_trainer_box.hpp"
#include "lapsurgie/sim/trainer_box.hpp"
#include "lapsurgie/teleop/config_file.hpp"

namespace lapsurgie::calibration {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

fs::path resources_dir() { return fs::path(LAPSURGIE_SHIPPED_PROFILE_FILE).parent_path().parent_path(); }

json shipped_document() {
  std::ifstream stream(resources_dir() / "config" / "console-default.json");
  return json::parse(stream);
}

std::string refusal(const json& document) {
  const auto parsed = teleop::parse_config(document.dump(), "bad.json", resources_dir());
  EXPECT_FALSE(parsed.has_value());
  return parsed ? std::string() : parsed.error().message;
}

TEST(CalibrationConfig, TheShippedSectionNamesTheSimulatorsCamerasAndTheShippedTargets) {
  const CalibrationConfig& config = teleop::default_config().calibration;
  EXPECT_TRUE(config.present);
  EXPECT_TRUE(config.directory.empty()) << "the user's data directory";
  EXPECT_DOUBLE_EQ(config.max_age, 24.0 * 3600.0);
  EXPECT_EQ(config.trainer_board.markers.size(), shipped_trainer_board().markers.size());
  EXPECT_EQ(config.charuco_target.squares_x, shipped_charuco_board().squares_x);
  EXPECT_EQ(config.calibration_camera_port, 5602);
  EXPECT_EQ(config.calibration_camera_intrinsics.width, 1280);
  EXPECT_DOUBLE_EQ(config.endoscope_intrinsics.fx, 914.0);
  // The camera looks at the lid: the lid centre is in front of it.
  const Eigen::Vector3d cam_p_lid = config.base_T_calibration_camera.inverse() * Eigen::Vector3d(0.35, 0.0, -0.10);
  EXPECT_GT(cam_p_lid.z(), 0.3);
  EXPECT_LT(cam_p_lid.head<2>().norm() / cam_p_lid.z(), 0.1) << "near the optical axis";
}

TEST(CalibrationConfig, TheShippedCamerasAreTheSimulatorsAndTheBoardPortsItsPorts) {
  const CalibrationConfig& config = teleop::default_config().calibration;
  const sim::TrainerBox& box = sim::shipped_trainer_box();
  EXPECT_TRUE(config.base_T_calibration_camera.isApprox(box.calibration_camera.base_T_cam, 1e-15));
  EXPECT_DOUBLE_EQ(config.calibration_camera_intrinsics.fx, box.calibration_camera.camera.fx);
  EXPECT_DOUBLE_EQ(config.calibration_camera_intrinsics.cx, box.calibration_camera.camera.cx);
  EXPECT_EQ(config.calibration_camera_intrinsics.width, box.calibration_camera.camera.eye_width);
  for (teleop::Arm arm : teleop::kArms) {
    const Eigen::Vector3d base_p_port = box.base_T_board * config.trainer_board.port(arm);
    EXPECT_LT((base_p_port - box.port(arm)).norm(), 1e-12) << teleop::to_string(arm);
    EXPECT_LT((base_p_port - teleop::default_config().arm(arm).base_p_rcm).norm(), 1e-12);
  }
}

TEST(CalibrationConfig, AFileWithoutTheSectionGetsTheDefaults) {
  json document = shipped_document();
  document.erase("calibration");
  const auto parsed = teleop::parse_config(document.dump(), "old.json", resources_dir());
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  EXPECT_FALSE(parsed->calibration.present);
  EXPECT_EQ(parsed->calibration.trainer_board.markers.size(), shipped_trainer_board().markers.size());
}

TEST(CalibrationConfig, ARelativeDirectoryIsRelativeToTheConfigurationFile) {
  json document = shipped_document();
  document["calibration"]["directory"] = "cal";
  const auto parsed = teleop::parse_config(document.dump(), "x.json", "/etc/lapsurgie");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  EXPECT_EQ(parsed->calibration.directory, fs::path("/etc/lapsurgie/cal"));
}

TEST(CalibrationConfig, BadValuesAreRefusedWithTheKeyAndTheRule) {
  struct Case {
    const char* pointer;
    json value;
    const char* message;
  };
  const Case cases[] = {
      {"/calibration/max_age_h", 0, "bad.json: key 'calibration.max_age_h': must be a number in (0, 8760] h (got 0)"},
      {"/calibration/calibration_camera/video_port", 70000,
       "bad.json: key 'calibration.calibration_camera.video_port': must be an integer in [1, 65535] (got 70000)"},
      {"/calibration/endoscope_intrinsics/focal_length_px/1", -1,
       "bad.json: key 'calibration.endoscope_intrinsics.focal_length_px[1]': must be a number > 0 px (got -1)"},
      {"/calibration/endoscope_intrinsics/distortion", json::array({0, 0, 0}),
       "bad.json: key 'calibration.endoscope_intrinsics.distortion': must be [k1, k2, p1, p2, k3] (got 3 numbers)"},
      {"/calibration/calibration_camera/intrinsics/principal_point_px", json::array({2000, 300}),
       "bad.json: key 'calibration.calibration_camera.intrinsics.principal_point_px': must lie inside the image "
       "(got [2000, 300])"},
      {"/calibration/directory", 3,
       "bad.json: key 'calibration.directory': must be a string: the calibration directory (\"\": the user's) "
       "(got 3)"},
  };
  for (const Case& c : cases) {
    json document = shipped_document();
    document[json::json_pointer(c.pointer)] = c.value;
    EXPECT_EQ(refusal(document), c.message) << c.pointer;
  }
  json missing = shipped_document();
  missing["calibration"].erase("endoscope_intrinsics");
  EXPECT_NE(refusal(missing).find("endoscope_intrinsics"), std::string::npos);
  json unknown_board = shipped_document();
  unknown_board["calibration"]["trainer_board"] = "no-such-board.json";
  const std::string message = refusal(unknown_board);
  EXPECT_NE(message.find("key 'calibration.trainer_board': cannot be used: "), std::string::npos) << message;
  EXPECT_NE(message.find("no-such-board.json"), std::string::npos) << message;
}

TEST(CalibrationConfig, TheLoopGetsThePortOfAValidCalibrationOrTheReason) {
  CalibrationSet set;
  set.rcm_status.reason = "/cal/rcm.json is missing";
  const teleop::RcmCalibration none = rcm_calibration_for(set, teleop::Arm::left);
  EXPECT_FALSE(none.valid);
  EXPECT_EQ(none.reason, "no valid RCM calibration: /cal/rcm.json is missing");

  RcmResult result;
  result.base_p_rcm = {Eigen::Vector3d(0.35, 0.061, -0.1), Eigen::Vector3d(0.35, -0.059, -0.1)};
  set.rcm = result;
  set.rcm_status = {true, {}, "/cal/rcm.json", 1};
  const teleop::RcmCalibration right = rcm_calibration_for(set, teleop::Arm::right);
  ASSERT_TRUE(right.valid);
  EXPECT_EQ(right.base_p_rcm, Eigen::Vector3d(0.35, -0.059, -0.1));
}

}  // namespace
}  // namespace lapsurgie::calibration
