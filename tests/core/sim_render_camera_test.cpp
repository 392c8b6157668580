// Stereo camera of the simulated endoscope: the default, the eye geometry,
// and the file parser's refusals (naming the file, the key and the rule).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "lapsurgie/sim/stereo_camera.hpp"

namespace lapsurgie::sim {
namespace {

using nlohmann::json;

json good_document() {
  return json::parse(R"({
    "note": "test camera",
    "eye_size_px": [640, 480],
    "fps": 30,
    "focal_length_px": [500.0, 510.0],
    "principal_point_px": [320.0, 240.0],
    "baseline_mm": 4.0
  })");
}

std::string refusal(const json& document) {
  const auto parsed = parse_stereo_camera(document.dump(), "cam.json");
  EXPECT_FALSE(parsed.has_value()) << document.dump();
  if (parsed) return {};
  EXPECT_EQ(parsed.error().message.rfind("cam.json: ", 0), 0u) << parsed.error().message;
  return parsed.error().message;
}

TEST(StereoCamera, DefaultIs720pAt60HzWithAbout70DegreesAnd5Millimetres) {
  const StereoCamera& c = kDefaultStereoCamera;
  EXPECT_EQ(find_stereo_camera_violation(c), "");
  EXPECT_EQ(c.eye_width, 1280);
  EXPECT_EQ(c.eye_height, 720);
  EXPECT_DOUBLE_EQ(c.fps, 60.0);
  EXPECT_DOUBLE_EQ(c.baseline, 0.005);
  EXPECT_NEAR(c.horizontal_fov() * 180.0 / 3.14159265358979323846, 70.0, 0.5);
}

TEST(StereoCamera, RightEyeIsShiftedAlongCamXByTheBaseline) {
  const StereoCamera& c = kDefaultStereoCamera;
  const Eigen::Vector3d cam_p(0.01, -0.02, 0.1);
  EXPECT_TRUE(c.cam_T_eye(Eye::left).isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(c.cam_T_eye(Eye::right).translation().isApprox(Eigen::Vector3d(0.005, 0, 0)));
  EXPECT_TRUE((c.cam_T_eye(Eye::right) * c.eye_point(Eye::right, cam_p)).isApprox(cam_p));
  const Eigen::Vector2d left = c.project(Eye::left, cam_p);
  const Eigen::Vector2d right = c.project(Eye::right, cam_p);
  EXPECT_NEAR(left.x() - right.x(), c.fx * c.baseline / cam_p.z(), 1e-9);
  EXPECT_NEAR(left.y(), right.y(), 1e-12);
  EXPECT_NEAR(left.x(), c.fx * 0.1 + c.cx, 1e-9);
}

TEST(StereoCamera, ParsesTheFileFormWithTheBaselineInMillimetres) {
  const auto parsed = parse_stereo_camera(good_document().dump(), "cam.json");
  ASSERT_TRUE(parsed) << parsed.error().message;
  EXPECT_EQ(parsed->eye_width, 640);
  EXPECT_EQ(parsed->eye_height, 480);
  EXPECT_DOUBLE_EQ(parsed->fps, 30.0);
  EXPECT_DOUBLE_EQ(parsed->fx, 500.0);
  EXPECT_DOUBLE_EQ(parsed->fy, 510.0);
  EXPECT_DOUBLE_EQ(parsed->cx, 320.0);
  EXPECT_DOUBLE_EQ(parsed->cy, 240.0);
  EXPECT_DOUBLE_EQ(parsed->baseline, 0.004);
}

TEST(StereoCamera, RefusesBadValuesNamingTheKeyAndTheRule) {
  struct Case {
    const char* key;
    json value;
    const char* expected;  // part of the message
  };
  const Case cases[] = {
      {"baseline_mm", -1.0, "key 'baseline_mm': must be a number in (0, 100] mm (got -1)"},
      {"baseline_mm", 0.0, "key 'baseline_mm': must be a number in (0, 100] mm (got 0)"},
      {"baseline_mm", "5", "key 'baseline_mm': must be a number in mm"},
      {"fps", 0.0, "key 'fps': must be a number in (0, 240] Hz (got 0)"},
      {"fps", 1000.0, "key 'fps': must be a number in (0, 240] Hz (got 1000)"},
      {"eye_size_px", json::array({641, 480}), "key 'eye_size_px': must be even integers"},
      {"eye_size_px", json::array({640.5, 480}),
       "key 'eye_size_px': must be [width, height], two integers"},
      {"eye_size_px", json::array({640}), "key 'eye_size_px': must be [width, height]"},
      {"eye_size_px", json::array({32, 480}),
       "key 'eye_size_px': must be even integers, width and height in [64, 4096] px (got 32)"},
      {"eye_size_px", json::array({1e12, 480}), "key 'eye_size_px': must be even integers"},
      {"focal_length_px", json::array({-500.0, 500.0}),
       "key 'focal_length_px': must be two positive numbers in px"},
      {"focal_length_px", json::array({1.0, 1.0}),
       "key 'focal_length_px': must give a horizontal field of view in [1, 170] deg"},
      {"principal_point_px", json::array({700.0, 240.0}),
       "key 'principal_point_px': must lie inside the eye image"},
      {"note", 3, "key 'note': must be a string"},
  };
  for (const Case& c : cases) {
    json document = good_document();
    document[c.key] = c.value;
    EXPECT_NE(refusal(document).find(c.expected), std::string::npos)
        << c.key << " = " << c.value.dump() << ": " << refusal(document);
  }
}

TEST(StereoCamera, RefusesMissingAndUnknownKeysAndBrokenJson) {
  json missing = good_document();
  missing.erase("baseline_mm");
  EXPECT_NE(refusal(missing).find("key 'baseline_mm': missing"), std::string::npos);
  json unknown = good_document();
  unknown["baseline_m"] = 0.005;
  EXPECT_NE(refusal(unknown).find("key 'baseline_m': unknown key"), std::string::npos);
  const auto broken = parse_stereo_camera("{\"fps\": ", "cam.json");
  ASSERT_FALSE(broken);
  EXPECT_EQ(broken.error().message.rfind("cam.json: ", 0), 0u);
  const auto absent = load_stereo_camera("/nonexistent/cam.json");
  ASSERT_FALSE(absent);
  EXPECT_NE(absent.error().message.find("/nonexistent/cam.json"), std::string::npos);
}

TEST(StereoCamera, ViolationNamesTheKeyForCameraBuiltInCode) {
  StereoCamera camera;
  camera.fps = -5.0;
  EXPECT_EQ(find_stereo_camera_violation(camera),
            "key 'fps': must be a number in (0, 240] Hz (got -5)");
  camera = StereoCamera{};
  camera.eye_width = 1281;
  EXPECT_NE(find_stereo_camera_violation(camera).find("key 'eye_size_px'"), std::string::npos);
}

}  // namespace
}  // namespace lapsurgie::sim
