// Board geometry, the camera model's checks and projection, and the UTC
// timestamps of calibrations.
#include <gtest/gtest.h>

#include <cmath>

#include "calibration_fixtures.hpp"
#include "lapsurgie/calibration/results.hpp"

namespace lapsurgie::calibration {
namespace {

TEST(CalibrationGeometry, CharucoCornersCountAlongXFirst) {
  const auto board = testing::wrist_target();  // 5×4 squares of 6 mm
  EXPECT_EQ(board.corner_count(), 12);
  EXPECT_EQ(board.marker_count(), 10);
  EXPECT_TRUE(board.corner(0).isApprox(Eigen::Vector3d{0.006, 0.006, 0.0}));
  EXPECT_TRUE(board.corner(3).isApprox(Eigen::Vector3d{0.024, 0.006, 0.0}));
  EXPECT_TRUE(board.corner(4).isApprox(Eigen::Vector3d{0.006, 0.012, 0.0}));
}

TEST(CalibrationGeometry, MarkerCornersStartTopLeftAndTurnWithTheMarker) {
  BoardMarker marker;
  marker.size = 0.030;
  marker.board_p_center = {0.1, 0.0};
  const auto corners = marker.corners();
  EXPECT_TRUE(corners[0].isApprox(Eigen::Vector3d{0.085, 0.015, 0.0}));
  EXPECT_TRUE(corners[2].isApprox(Eigen::Vector3d{0.115, -0.015, 0.0}));
  marker.rotation = testing::deg(90.0);
  EXPECT_TRUE(marker.corners()[0].isApprox(Eigen::Vector3d{0.085, -0.015, 0.0}));
  const auto board = testing::trainer_board();
  ASSERT_NE(board.marker(17), nullptr);
  EXPECT_EQ(board.marker(17)->id, 17);
  EXPECT_EQ(board.marker(3), nullptr);
}

TEST(CalibrationGeometry, IntrinsicsViolationsSayWhatIsWrong) {
  auto camera = testing::test_camera(true);
  EXPECT_EQ(find_intrinsics_violation(camera), "");
  camera.fx = -3.0;
  EXPECT_EQ(find_intrinsics_violation(camera), "focal length must be > 0 px (got fx -3, fy 912)");
  camera = testing::test_camera(false);
  camera.cx = 2000.0;
  EXPECT_EQ(find_intrinsics_violation(camera).rfind("principal point must lie in the 1280×720 px image", 0), 0u);
  camera = testing::test_camera(false);
  camera.distortion[1] = std::nan("");
  EXPECT_EQ(find_intrinsics_violation(camera), "distortion coefficients must be finite");
  EXPECT_TRUE(camera.camera_matrix().isApprox(testing::test_camera(false).camera_matrix()));
}

TEST(CalibrationGeometry, ProjectionIsPinholeWithoutDistortionAndNaNBehind) {
  const auto camera = testing::test_camera(false);
  const auto pixels = project_points(camera, {{0.1, -0.05, 1.0}, {0.0, 0.0, -1.0}});
  EXPECT_NEAR(pixels[0].x(), camera.cx + 0.1 * camera.fx, 1e-9);
  EXPECT_NEAR(pixels[0].y(), camera.cy - 0.05 * camera.fy, 1e-9);
  EXPECT_TRUE(std::isnan(pixels[1].x()));
  const auto distorted = project_points(testing::test_camera(true), {{0.3, 0.2, 1.0}});
  EXPECT_LT(distorted[0].x(), camera.cx + 0.3 * camera.fx);  // barrel: pulled in
}

TEST(CalibrationGeometry, UtcTimesRoundTrip) {
  EXPECT_EQ(format_utc(0), "1970-01-01T00:00:00.000Z");
  const UnixMillis time = 1797304645678;  // 2026-12-15T03:17:25.678Z
  EXPECT_EQ(format_utc(time), "2026-12-15T03:17:25.678Z");
  const auto parsed = parse_utc("2026-12-15T03:17:25.678Z");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  EXPECT_EQ(parsed.value(), time);
  EXPECT_EQ(parse_utc("2026-12-15T03:17:25Z").value(), time - 678);
  for (const char* bad : {"2026-12-15 03:17:25Z", "2026-13-15T03:17:25Z", "2026-02-30T00:00:00Z",
                          "2026-12-15T03:17:25.6Z", "2026-12-15T03:17:25+01:00", ""}) {
    const auto refused = parse_utc(bad);
    EXPECT_FALSE(refused.has_value()) << bad;
    if (!refused) EXPECT_NE(refused.error().message.find("is not ISO 8601 UTC"), std::string::npos);
  }
}

}  // namespace
}  // namespace lapsurgie::calibration
