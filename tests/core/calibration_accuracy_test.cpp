// The calibrations on synthetic views with known truth (noise, blur, lens
// distortion, partial occlusion): focal length within 0.5 %, the RCM within
// 1 mm with a moved frame rejected, the registration within 0.5° and 2 mm.
#include <gtest/gtest.h>

#include <random>

#include "calibration_fixtures.hpp"
#include "lapsurgie/calibration/detection.hpp"
#include "lapsurgie/calibration/solvers.hpp"
#include "lapsurgie/calibration/synthetic.hpp"

namespace lapsurgie::calibration {
namespace {

using testing::deg;

Eigen::Matrix3d turn(double about_x, double about_y, double about_z) {
  return (Eigen::AngleAxisd(about_x, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(about_y, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(about_z, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

// cam_T_board putting the board point `board_p` on pixel (u, v) at depth z, turned by R.
Eigen::Isometry3d board_at(const CameraIntrinsics& camera, const Eigen::Vector3d& board_p, double u,
                           double v, double z, const Eigen::Matrix3d& rotation) {
  Eigen::Isometry3d cam_T_board = Eigen::Isometry3d::Identity();
  cam_T_board.linear() = rotation;
  const Eigen::Vector3d cam_p{(u - camera.cx) / camera.fx * z, (v - camera.cy) / camera.fy * z, z};
  cam_T_board.translation() = cam_p - rotation * board_p;
  return cam_T_board;
}

TEST(CalibrationAccuracy, IntrinsicsFromTwentyNoisyDistortedViews) {
  constexpr std::uint32_t kSeed = 20261215;
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  std::printf("intrinsics views seed %u\n", kSeed);
  std::mt19937 random(kSeed);
  std::uniform_real_distribution<double> tilt(-deg(30.0), deg(30.0));
  std::uniform_real_distribution<double> spin(-deg(15.0), deg(15.0));
  std::uniform_real_distribution<double> depth(0.45, 0.65);
  const auto camera = testing::test_camera(true);
  const auto board = testing::intrinsics_board();
  const Eigen::Vector3d centre{board.squares_x * board.square_length / 2,
                               board.squares_y * board.square_length / 2, 0.0};
  std::vector<Detection> views;
  for (int i = 0; i < 20; ++i) {
    // The board's centre over a 5×4 grid of the image, so that corners reach every cell.
    const double u = 160.0 + (i % 5) * 240.0;
    const double v = 110.0 + ((i / 5) % 4) * 165.0;
    const auto cam_T_board = board_at(camera, centre, u, v, depth(random),
                                      turn(tilt(random), tilt(random), spin(random)));
    ImageEffects effects;
    effects.noise_sigma = 2.5;
    effects.blur_sigma_px = 0.8 + 0.4 * (i % 3) / 2.0;
    effects.seed = kSeed + static_cast<std::uint32_t>(i);
    if (i % 4 == 1) effects.occluder = PixelRect{static_cast<int>(u) - 60, static_cast<int>(v), 140, 160};
    auto detection = detect_charuco(render_charuco_view(board, camera, cam_T_board, effects).view(), board);
    if (detection.corners.size() >= 8) views.push_back(std::move(detection));
  }
  ASSERT_GE(views.size(), 18u);
  const auto result = solve_intrinsics(views, board, camera.width, camera.height);
  ASSERT_TRUE(result.has_value()) << result.error().message;
  const auto& k = result->intrinsics;
  std::printf("fx %.2f fy %.2f cx %.2f cy %.2f k1 %.4f k2 %.4f rms %.3f px coverage %.2f\n", k.fx, k.fy,
              k.cx, k.cy, k.distortion[0], k.distortion[1], result->rms_reprojection_px, result->coverage);
  EXPECT_NEAR(k.fx, camera.fx, camera.fx * 0.005);
  EXPECT_NEAR(k.fy, camera.fy, camera.fy * 0.005);
  std::printf("stddev fx %.2f fy %.2f cx %.2f cy %.2f px\n", result->stddev_px[0], result->stddev_px[1],
              result->stddev_px[2], result->stddev_px[3]);
  // The principal point trades off against the tangential terms: a few px.
  EXPECT_NEAR(k.cx, camera.cx, 6.0);
  EXPECT_NEAR(k.cy, camera.cy, 6.0);
  EXPECT_LT(result->rms_reprojection_px, 0.5);
  EXPECT_GE(result->max_frame_rms_px, result->rms_reprojection_px * 0.5);
  EXPECT_GT(result->stddev_px[0], 0.0);
  EXPECT_EQ(result->frames_used, static_cast<int>(views.size()));
  EXPECT_GT(result->coverage, 0.6);
  EXPECT_EQ(result->board, board.source);
}

TEST(CalibrationAccuracy, RcmFromTwelveFramesWithOneMovedBoard) {
  const auto camera = testing::test_camera(false);
  const auto board = testing::trainer_board();
  // The calibration camera above the lid, 0.55 m from it, looking down and forward.
  Eigen::Isometry3d base_T_camera = Eigen::Isometry3d::Identity();
  base_T_camera.linear() = turn(deg(-150.0), deg(5.0), deg(90.0));
  base_T_camera.translation() = Eigen::Vector3d{0.20, -0.05, 0.95};
  const auto cam_T_board = testing::looking_at({0.06, -0.28, 0.47}, {0, 0, 0}, {0, -1, 0});
  std::printf("board at %.3f m from the camera\n", cam_T_board.translation().norm());
  const Eigen::Isometry3d base_T_board = base_T_camera * cam_T_board;
  std::vector<ViewPose> frames;
  for (int i = 0; i < 12; ++i) {
    Eigen::Isometry3d pose = cam_T_board;
    if (i == 7) pose = cam_T_board * Eigen::Translation3d(0.005, 0.0, 0.0);  // someone knocked it
    ImageEffects effects;
    effects.noise_sigma = 2.0 + (i % 2);
    effects.blur_sigma_px = 0.8 + 0.2 * (i % 3);
    effects.seed = 100u + static_cast<std::uint32_t>(i);
    if (i % 5 == 2) effects.occluder = PixelRect{500, 250, 120, 120};
    SCOPED_TRACE("frame " + std::to_string(i) + " noise seed " + std::to_string(effects.seed));
    const auto detection =
        detect_trainer_board(render_trainer_board_view(board, camera, pose, effects).view(), board);
    const auto view = trainer_board_pose(detection, board, camera, 4);
    ASSERT_TRUE(view.has_value()) << view.error().message;
    frames.push_back(view.value());
  }
  const auto result = solve_rcm(frames, board, base_T_camera, camera);
  ASSERT_TRUE(result.has_value()) << result.error().message;
  EXPECT_EQ(result->frames_rejected, 1);
  EXPECT_EQ(result->frames_used, 11);
  EXPECT_EQ(result->markers_used, 8);
  for (const auto arm : teleop::kArms) {
    const std::size_t a = teleop::index_of(arm);
    const Eigen::Vector3d truth = base_T_board * board.port(arm);
    const double error = (result->base_p_rcm[a] - truth).norm();
    std::printf("%s port error %.3f mm, spread %.3f mm\n", std::string(teleop::to_string(arm)).c_str(),
                error * 1000.0, result->port_spread[a] * 1000.0);
    EXPECT_LT(error, 0.001);
    EXPECT_LT(result->port_spread[a], 0.001);
  }
  EXPECT_LT(result->rms_reprojection_px, RcmRules{}.max_rms_reprojection_px);
  EXPECT_LT(result->board_translation_spread, 0.001);
}

TEST(CalibrationAccuracy, RegistrationFromTwelveWristPoses) {
  constexpr std::uint32_t kSeed = 4242;
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  std::printf("registration poses seed %u\n", kSeed);
  std::mt19937 random(kSeed);
  std::uniform_real_distribution<double> tilt(-deg(22.0), deg(22.0));
  std::uniform_real_distribution<double> spin(-deg(40.0), deg(40.0));
  std::uniform_real_distribution<double> depth(0.08, 0.10);
  std::uniform_real_distribution<double> shift(-120.0, 120.0);
  const auto camera = testing::test_camera(true);
  const auto target = testing::wrist_target();
  Eigen::Isometry3d base_T_cam = Eigen::Isometry3d::Identity();  // the endoscope, truth
  base_T_cam.linear() = turn(deg(-120.0), deg(10.0), deg(-85.0));
  base_T_cam.translation() = Eigen::Vector3d{0.35, 0.02, 0.30};
  Eigen::Isometry3d gripper_T_target = Eigen::Isometry3d::Identity();  // the target on the wrist
  gripper_T_target.linear() = turn(deg(90.0), 0.0, deg(30.0));
  gripper_T_target.translation() = Eigen::Vector3d{0.004, -0.012, 0.020};
  const Eigen::Vector3d centre{0.015, 0.012, 0.0};
  std::vector<HandEyeSample> samples;
  for (int i = 0; i < 12; ++i) {
    const auto cam_T_target = board_at(camera, centre, camera.cx + shift(random), camera.cy + shift(random),
                                       depth(random), turn(tilt(random), tilt(random), spin(random)));
    ImageEffects effects;
    effects.noise_sigma = 2.0 + 0.5 * (i % 3);
    effects.blur_sigma_px = 0.8 + 0.2 * (i % 3);
    effects.seed = kSeed + static_cast<std::uint32_t>(i);
    const auto detection =
        detect_charuco(render_charuco_view(target, camera, cam_T_target, effects).view(), target, &camera);
    const auto view = charuco_pose(detection, target, camera);
    ASSERT_TRUE(view.has_value()) << "pose " << i << ": " << view.error().message;
    samples.push_back({base_T_cam * cam_T_target * gripper_T_target.inverse(), view.value()});
  }
  const auto result = solve_registration(samples, camera);
  ASSERT_TRUE(result.has_value()) << result.error().message;
  const double rotation_error = Eigen::AngleAxisd(result->base_T_cam.linear().transpose() * base_T_cam.linear()).angle();
  const double translation_error = (result->base_T_cam.translation() - base_T_cam.translation()).norm();
  std::printf("base_T_cam error %.3f° %.3f mm; spreads %.3f° %.3f mm; rms %.3f px; range %.1f°\n",
              rotation_error * 180.0 / testing::kPi, translation_error * 1000.0,
              result->rotation_spread * 180.0 / testing::kPi, result->translation_spread * 1000.0,
              result->rms_reprojection_px, result->rotation_range * 180.0 / testing::kPi);
  EXPECT_GE(result->rotation_range, deg(30.0));
  EXPECT_LT(rotation_error, deg(0.5));
  EXPECT_LT(translation_error, 0.002);
  EXPECT_LT((result->gripper_T_target.translation() - gripper_T_target.translation()).norm(), 0.002);
  EXPECT_LT(result->rms_reprojection_px, 2.0);
  EXPECT_EQ(result->poses_used + result->poses_rejected, 12);
  EXPECT_EQ(result->method, "park");
}

}  // namespace
}  // namespace lapsurgie::calibration
