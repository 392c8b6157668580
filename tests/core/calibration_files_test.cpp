// The calibration result documents (calibration_files.hpp): written and read
// back to the printed precision, refusals word for word.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "calibration_files_fixtures.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::calibration {
namespace {

using nlohmann::json;
using namespace calibration_fixtures;

// Half a unit of the last printed decimal (mm, deg, px to 6; unitless to 12).
constexpr double kMetre = 0.5e-9 + 1e-15;
constexpr double kRadian = 0.5e-6 * M_PI / 180.0 + 1e-15;
constexpr double kPixel = 0.5e-6 + 1e-12;
constexpr double kUnitless = 0.5e-12 + 1e-15;

void expect_same_intrinsics(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_NEAR(a.fx, b.fx, kPixel);
  EXPECT_NEAR(a.fy, b.fy, kPixel);
  EXPECT_NEAR(a.cx, b.cx, kPixel);
  EXPECT_NEAR(a.cy, b.cy, kPixel);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(a.distortion[i], b.distortion[i], kUnitless) << i;
}

void expect_same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_LT((a.translation() - b.translation()).cwiseAbs().maxCoeff(), kMetre);
  EXPECT_LT(math::rotation_distance(a.linear(), b.linear()), 1e-11);
}

TEST(CalibrationFiles, IntrinsicsRoundTripToThePrintedPrecision) {
  const IntrinsicsResult original = sample_intrinsics();
  const std::string text = intrinsics_to_json(original);
  const json document = json::parse(text);
  EXPECT_EQ(document.at("kind"), "lapsurgie.calibration.intrinsics");
  EXPECT_EQ(document.at("version"), 1);
  EXPECT_EQ(document.at("time_utc"), "2026-03-01T10:00:00.250Z");
  EXPECT_EQ(document.at("intrinsics").at("focal_length_px")[0], 914.123457);
  const auto read = parse_intrinsics_file(text, "intrinsics-endoscope.json");
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->camera, original.camera);
  expect_same_intrinsics(read->intrinsics, original.intrinsics);
  EXPECT_NEAR(read->rms_reprojection_px, original.rms_reprojection_px, kPixel);
  EXPECT_NEAR(read->max_frame_rms_px, original.max_frame_rms_px, kPixel);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(read->stddev_px[i], original.stddev_px[i], kPixel);
  EXPECT_EQ(read->frames_used, original.frames_used);
  EXPECT_EQ(read->corners_used, original.corners_used);
  EXPECT_NEAR(read->coverage, original.coverage, kUnitless);
  EXPECT_EQ(read->board, original.board);
  EXPECT_EQ(read->inputs, original.inputs);
  EXPECT_EQ(read->time, original.time);
  EXPECT_EQ(intrinsics_to_json(read.value()), text) << "read back, it says the same";
}

TEST(CalibrationFiles, RcmRoundTripToThePrintedPrecision) {
  const RcmResult original = sample_rcm();
  const std::string text = rcm_to_json(original);
  const json document = json::parse(text);
  EXPECT_EQ(document.at("rcm_mm").at("left")[1], 60.000123);
  EXPECT_EQ(document.at("residuals").at("port_spread_mm").at("right"), 0.3125);
  const auto read = parse_rcm_file(text, "rcm.json");
  ASSERT_TRUE(read) << read.error().message;
  for (std::size_t arm = 0; arm < 2; ++arm) {
    EXPECT_LT((read->base_p_rcm[arm] - original.base_p_rcm[arm]).cwiseAbs().maxCoeff(), kMetre);
    EXPECT_NEAR(read->port_spread[arm], original.port_spread[arm], kMetre);
  }
  EXPECT_NEAR(read->board_rotation_spread, original.board_rotation_spread, kRadian);
  EXPECT_NEAR(read->board_translation_spread, original.board_translation_spread, kMetre);
  EXPECT_NEAR(read->rms_reprojection_px, original.rms_reprojection_px, kPixel);
  EXPECT_EQ(read->frames_used, original.frames_used);
  EXPECT_EQ(read->frames_rejected, original.frames_rejected);
  EXPECT_EQ(read->markers_used, original.markers_used);
  expect_same_pose(read->base_T_board, original.base_T_board);
  expect_same_pose(read->base_T_camera, original.base_T_camera);
  expect_same_intrinsics(read->intrinsics, original.intrinsics);
  EXPECT_EQ(read->board, original.board);
  EXPECT_EQ(read->inputs, original.inputs);
  EXPECT_EQ(read->time, original.time);
  EXPECT_EQ(rcm_to_json(read.value()), text);
}

TEST(CalibrationFiles, RegistrationRoundTripToThePrintedPrecision) {
  const RegistrationResult original = sample_registration();
  const std::string text = registration_to_json(original);
  const auto read = parse_registration_file(text, "registration.json");
  ASSERT_TRUE(read) << read.error().message;
  expect_same_pose(read->base_T_cam, original.base_T_cam);
  expect_same_pose(read->gripper_T_target, original.gripper_T_target);
  EXPECT_NEAR(read->rotation_spread, original.rotation_spread, kRadian);
  EXPECT_NEAR(read->translation_spread, original.translation_spread, kMetre);
  EXPECT_NEAR(read->rms_reprojection_px, original.rms_reprojection_px, kPixel);
  EXPECT_NEAR(read->rotation_range, original.rotation_range, kRadian);
  EXPECT_EQ(read->poses_used, original.poses_used);
  EXPECT_EQ(read->poses_rejected, original.poses_rejected);
  EXPECT_EQ(read->method, original.method);
  expect_same_intrinsics(read->intrinsics, original.intrinsics);
  EXPECT_EQ(read->board, original.board);
  EXPECT_EQ(read->inputs, original.inputs);
  EXPECT_EQ(read->time, original.time);
  EXPECT_EQ(registration_to_json(read.value()), text);
}

std::string rcm_refusal(const json& document) {
  const auto read = parse_rcm_file(document.dump(), "rcm.json");
  EXPECT_FALSE(read.has_value()) << document.dump();
  return read ? std::string() : read.error().message;
}

TEST(CalibrationFiles, RefusalsNameTheFileTheKeyAndTheRule) {
  const json good = json::parse(rcm_to_json(sample_rcm()));
  json bad = good;
  bad["version"] = 2;
  bad["new_key_of_version_2"] = true;
  EXPECT_EQ(rcm_refusal(bad), "rcm.json: key 'version': must be 1 (got 2)");
  bad = good;
  bad["kind"] = "lapsurgie.calibration.registration";
  EXPECT_EQ(rcm_refusal(bad), "rcm.json: key 'kind': must be \"lapsurgie.calibration.rcm\" (got "
                              "\"lapsurgie.calibration.registration\")");
  bad = good;
  bad["residuals"]["port_spread_mm"]["left"] = -0.1;
  EXPECT_EQ(rcm_refusal(bad),
            "rcm.json: key 'residuals.port_spread_mm.left': must be a number ≥ 0 in mm (got -0.1)");
  bad = good;
  bad["time_utc"] = "yesterday";
  EXPECT_EQ(rcm_refusal(bad), "rcm.json: key 'time_utc': must be ISO 8601 UTC like "
                              "\"2026-12-15T03:04:05.678Z\" (got \"yesterday\")");
  bad = good;
  bad["base_T_board"]["q"] = {0, 0, 0, 2};
  EXPECT_EQ(rcm_refusal(bad), "rcm.json: key 'base_T_board.q': must be a unit quaternion "
                              "[x, y, z, w], |q| within 1e-06 of 1 (got |q| = 2)");
  bad = good;
  bad["base_T_board"]["p"] = {0, 0, 0};
  EXPECT_EQ(rcm_refusal(bad), "rcm.json: key 'base_T_board.p': unknown key (allowed: p_mm, q)");
  bad = good;
  bad["rcm_mm"]["right"] = {1, 2};
  EXPECT_EQ(rcm_refusal(bad),
            "rcm.json: key 'rcm_mm.right': must be an array of 3 finite numbers in mm (got [1,2])");
  bad = good;
  bad["residuals"]["frames_used"] = 2.5;
  EXPECT_EQ(rcm_refusal(bad),
            "rcm.json: key 'residuals.frames_used': must be an integer in [1, 1000000] (got 2.5)");
  bad = good;
  bad["intrinsics"]["principal_point_px"] = {2000, 300};
  EXPECT_EQ(rcm_refusal(bad), "rcm.json: key 'intrinsics.principal_point_px': must lie inside the "
                              "image (got [2000,300])");
  bad = good;
  bad.erase("inputs");
  EXPECT_EQ(rcm_refusal(bad), "rcm.json: key 'inputs': missing (every key is required)");

  json registration = json::parse(registration_to_json(sample_registration()));
  registration["method"] = "guess";
  const auto refused = parse_registration_file(registration.dump(), "registration.json");
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message, "registration.json: key 'method': must be one of tsai, park, "
                                     "horaud, andreff, daniilidis (got \"guess\")");
  json intrinsics = json::parse(intrinsics_to_json(sample_intrinsics()));
  intrinsics["camera"] = "../etc";
  const auto bad_camera = parse_intrinsics_file(intrinsics.dump(), "intrinsics.json");
  ASSERT_FALSE(bad_camera);
  EXPECT_EQ(bad_camera.error().message, "intrinsics.json: key 'camera': must be 1-64 of a-z, 0-9, "
                                        "'_' or '-' (got \"../etc\")");
  EXPECT_FALSE(parse_rcm_file("[]", "rcm.json"));
  EXPECT_FALSE(parse_rcm_file("{", "rcm.json"));
}

}  // namespace
}  // namespace lapsurgie::calibration
