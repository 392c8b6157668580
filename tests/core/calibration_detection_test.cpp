// Detection on synthetic views with known truth: every marker of the board
// found, the ChArUco corners within a small fraction of a pixel of the
// projection of the true corners, and the blur figure falling with blur.
#include <gtest/gtest.h>

#include <map>

#include "calibration_fixtures.hpp"
#include "lapsurgie/calibration/detection.hpp"
#include "lapsurgie/calibration/synthetic.hpp"

namespace lapsurgie::calibration {
namespace {

using testing::deg;
using testing::looking_at;

// Pixel error of each detected corner against the projected truth.
std::vector<double> corner_errors(const Detection& detection, const CharucoBoardSpec& board,
                                  const CameraIntrinsics& camera, const Eigen::Isometry3d& cam_T_board) {
  std::vector<double> errors;
  for (const auto& corner : detection.corners) {
    const auto truth = project_points(camera, {cam_T_board * board.corner(corner.id)});
    errors.push_back((truth[0] - corner.pixel).norm());
  }
  return errors;
}

double mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (const double v : values) sum += v;
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

TEST(CalibrationDetection, CharucoCornersMatchTheTruthThroughTheLens) {
  const auto board = testing::intrinsics_board();
  const auto camera = testing::test_camera(true);
  const Eigen::Vector3d centre{0.135, 0.09, 0.0};
  const auto cam_T_board = looking_at(centre + Eigen::Vector3d{0.12, -0.05, -0.45}, centre, {0.1, 1, 0});
  ImageEffects effects;
  effects.noise_sigma = 2.5;
  effects.blur_sigma_px = 1.0;
  effects.seed = 7;
  SCOPED_TRACE("noise seed 7");
  const auto image = render_charuco_view(board, camera, cam_T_board, effects);
  const auto detection = detect_charuco(image.view(), board, &camera);
  EXPECT_EQ(static_cast<int>(detection.markers.size()), board.marker_count());
  EXPECT_EQ(static_cast<int>(detection.corners.size()), board.corner_count());
  const auto errors = corner_errors(detection, board, camera, cam_T_board);
  EXPECT_LT(mean(errors), 0.1);
  EXPECT_LT(*std::max_element(errors.begin(), errors.end()), 0.3);
}

TEST(CalibrationDetection, TrainerBoardMarkersMatchTheTruth) {
  const auto board = testing::trainer_board();
  const auto camera = testing::test_camera(true);
  const auto cam_T_board = looking_at({0.08, -0.25, 0.50}, {0, 0, 0}, {0, -1, 0});
  ImageEffects effects;
  effects.noise_sigma = 2.0;
  effects.blur_sigma_px = 0.8;
  effects.seed = 11;
  SCOPED_TRACE("noise seed 11");
  const auto image = render_trainer_board_view(board, camera, cam_T_board, effects);
  const auto detection = detect_trainer_board(image.view(), board);
  ASSERT_EQ(detection.markers.size(), board.markers.size());
  std::vector<double> errors;
  for (const auto& seen : detection.markers) {
    const BoardMarker* marker = board.marker(seen.id);
    ASSERT_NE(marker, nullptr);
    const auto corners = marker->corners();
    for (std::size_t c = 0; c < 4; ++c) {
      const auto truth = project_points(camera, {cam_T_board * corners[c]});
      errors.push_back((truth[0] - seen.corners_px[c]).norm());
    }
  }
  // Sub-pixel refinement of a marker's outer corners leans a little into
  // the black square (blur rounds the corner); the pose tests show it stays small.
  EXPECT_LT(mean(errors), 0.35);
  EXPECT_LT(*std::max_element(errors.begin(), errors.end()), 0.8);
}

TEST(CalibrationDetection, OnlyTheBoardsIdsAreReported) {
  auto board = testing::wrist_target();
  const auto camera = testing::small_camera();
  const Eigen::Vector3d centre{0.015, 0.012, 0.0};
  const auto cam_T_board = looking_at(centre + Eigen::Vector3d{0, 0, -0.06}, centre, {0, 1, 0});
  const auto image = render_charuco_view(board, camera, cam_T_board);
  EXPECT_EQ(static_cast<int>(detect_charuco(image.view(), board).markers.size()), board.marker_count());
  board.first_marker_id = 30;  // another board of the same dictionary
  const auto other = detect_charuco(image.view(), board);
  EXPECT_TRUE(other.markers.empty());
  EXPECT_TRUE(other.corners.empty());
}

TEST(CalibrationDetection, SharpnessFallsWithBlurAndIsZeroWithoutMarkers) {
  const auto board = testing::trainer_board();
  const auto camera = testing::small_camera();
  const auto cam_T_board = looking_at({0.0, -0.1, 0.45}, {0, 0, 0}, {0, -1, 0});
  std::map<double, double> sharpness;
  for (const double blur : {0.0, 1.0, 2.0}) {
    ImageEffects effects;
    effects.noise_sigma = 2.5;
    effects.blur_sigma_px = blur;
    effects.seed = 3;
    const auto detection = detect_trainer_board(
        render_trainer_board_view(board, camera, cam_T_board, effects).view(), board);
    sharpness[blur] = detection.sharpness;
    std::printf("blur %.1f px: %zu markers, sharpness %.1f\n", blur, detection.markers.size(),
                detection.sharpness);
  }
  EXPECT_GT(sharpness[0.0], sharpness[1.0]);
  EXPECT_GT(sharpness[1.0], sharpness[2.0]);
  GrayImage grey;
  grey.width = 64;
  grey.height = 48;
  grey.pixels.assign(64 * 48, 128);
  EXPECT_EQ(detect_trainer_board(grey.view(), board).sharpness, 0.0);
  EXPECT_EQ(image_sharpness(grey.view()), 0.0);
}

TEST(CalibrationDetection, UnusableImagesGiveNothing) {
  const GrayImageView empty;
  EXPECT_TRUE(detect_charuco(empty, testing::wrist_target()).markers.empty());
  EXPECT_TRUE(detect_trainer_board(empty, testing::trainer_board()).markers.empty());
  auto board = testing::trainer_board();
  board.dictionary = "DICT_NOT_ONE";
  GrayImage grey;
  grey.width = 8;
  grey.height = 8;
  grey.pixels.assign(64, 128);
  EXPECT_TRUE(detect_trainer_board(grey.view(), board).markers.empty());
}

}  // namespace
}  // namespace lapsurgie::calibration
