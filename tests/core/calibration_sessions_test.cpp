// The capture sessions' refusals, each with the reason a technician reads:
// too few markers, blurred, board moved, the same view again, too few
// frames or poses, a residual over its rule, too little rotation.
#include <gtest/gtest.h>

#include "calibration_fixtures.hpp"
#include "lapsurgie/calibration/sessions.hpp"
#include "lapsurgie/calibration/synthetic.hpp"

namespace lapsurgie::calibration {
namespace {

using testing::deg;

bool starts_with(const std::string& text, const std::string& start) { return text.rfind(start, 0) == 0; }

struct TrainerScene {
  TrainerBoardSpec board = testing::trainer_board();
  CameraIntrinsics camera = testing::test_camera(false);
  Eigen::Isometry3d cam_T_board = testing::looking_at({0.06, -0.28, 0.47}, {0, 0, 0}, {0, -1, 0});
  GrayImage view(const ImageEffects& effects, const Eigen::Isometry3d& moved = Eigen::Isometry3d::Identity()) const {
    return render_trainer_board_view(board, camera, cam_T_board * moved, effects);
  }
};

ImageEffects noisy(std::uint32_t seed) {
  ImageEffects effects;
  effects.noise_sigma = 2.0;
  effects.blur_sigma_px = 0.8;
  effects.seed = seed;
  return effects;
}

TEST(CalibrationSessions, RcmRefusesTooFewMarkersBlurAndAMovedBoard) {
  const TrainerScene scene;
  RcmSession session(scene.board, scene.camera, Eigen::Isometry3d::Identity());
  SCOPED_TRACE("noise seeds 1-4");
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const auto check = session.add_frame(scene.view(noisy(seed)).view(), "capture " + std::to_string(seed));
    ASSERT_TRUE(check.kept()) << check.reason;
    ASSERT_TRUE(check.pose.has_value());
  }
  auto covered = noisy(4);
  covered.occluder = PixelRect{0, 0, 1280, 520};  // a sleeve over most of the lid
  const auto hidden = session.add_frame(scene.view(covered).view(), "hidden");
  EXPECT_EQ(hidden.verdict, FrameVerdict::too_few_markers);
  EXPECT_TRUE(starts_with(hidden.reason, std::to_string(hidden.detection.markers.size()) + " markers seen, 4 needed"))
      << hidden.reason;

  auto blurred = noisy(5);
  blurred.blur_sigma_px = 2.5;
  const auto soft = session.add_frame(scene.view(blurred).view(), "soft");
  EXPECT_EQ(soft.verdict, FrameVerdict::blurred) << soft.reason;
  EXPECT_TRUE(starts_with(soft.reason, "image blurred (sharpness ")) << soft.reason;
  EXPECT_NE(soft.reason.find(", needs 25): hold the board still / focus"), std::string::npos) << soft.reason;

  const auto knocked = session.add_frame(
      scene.view(noisy(6), Eigen::Isometry3d(Eigen::Translation3d(0.005, 0.0, 0.0))).view(), "knocked");
  EXPECT_EQ(knocked.verdict, FrameVerdict::inconsistent);
  EXPECT_TRUE(starts_with(knocked.reason, "board moved: 5.0 mm from the other frames (limit 2.0 mm)"))
      << knocked.reason;

  const auto progress = session.progress();
  EXPECT_EQ(progress.frames_kept, 3);
  EXPECT_EQ(progress.frames_refused, 3);
  EXPECT_EQ(progress.frames_needed, 10);
  EXPECT_DOUBLE_EQ(progress.coverage, 0.3);
  EXPECT_EQ(progress.last_reason, knocked.reason);
  const auto solved = session.solve(0);
  ASSERT_FALSE(solved.has_value());
  EXPECT_EQ(solved.error().message, "3 frames, 10 needed");
  session.clear();
  EXPECT_EQ(session.progress().frames_kept, 0);
}

TEST(CalibrationSessions, IntrinsicsRefusesTheSameViewAndTooFewViews) {
  const auto board = testing::intrinsics_board();
  const auto camera = testing::small_camera();
  const Eigen::Vector3d centre{0.135, 0.09, 0.0};
  const auto cam_T_board = testing::looking_at(centre + Eigen::Vector3d{0.05, 0.03, -0.5}, centre, {0, 1, 0});
  IntrinsicsSession session("endoscope", board);
  SCOPED_TRACE("noise seeds 1-2");
  auto effects = noisy(1);
  const auto first = session.add_frame(render_charuco_view(board, camera, cam_T_board, effects).view(), "a");
  ASSERT_TRUE(first.kept()) << first.reason;
  effects.seed = 2;
  const auto again = session.add_frame(render_charuco_view(board, camera, cam_T_board, effects).view(), "b");
  EXPECT_EQ(again.verdict, FrameVerdict::duplicate_view);
  EXPECT_EQ(again.reason, "view too close to capture 1: tilt or move the board");
  GrayImage blank;
  blank.width = camera.width;
  blank.height = camera.height;
  blank.pixels.assign(static_cast<std::size_t>(camera.width * camera.height), 128);
  const auto nothing = session.add_frame(blank.view(), "c");
  EXPECT_EQ(nothing.verdict, FrameVerdict::too_few_markers);
  EXPECT_EQ(nothing.reason, "0 board corners seen, 8 needed: show more of the board, closer");
  const auto progress = session.progress();
  EXPECT_EQ(progress.frames_kept, 1);
  EXPECT_GT(progress.coverage, 0.0);
  const auto solved = session.solve(0);
  ASSERT_FALSE(solved.has_value());
  EXPECT_EQ(solved.error().message, "1 views captured, 15 needed");
}

std::vector<ViewPose> steady_frames(int count, double rms_px) {
  std::vector<ViewPose> frames(static_cast<std::size_t>(count));
  for (auto& frame : frames) {
    frame.cam_T_board = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.55));
    frame.rms_reprojection_px = rms_px;
    frame.points_used = 32;
    frame.ids = {10, 11, 12, 13};
  }
  return frames;
}

TEST(CalibrationSessions, RcmSolveRefusesAResidualOverItsRule) {
  const auto frames = steady_frames(12, 1.8);
  const auto solved = solve_rcm(frames, testing::trainer_board(), Eigen::Isometry3d::Identity(),
                                testing::test_camera(false));
  ASSERT_FALSE(solved.has_value());
  EXPECT_EQ(solved.error().message,
            "residual 1.80 px over the 1.00 px limit: check the camera intrinsics and the board definition");
  const auto fine = solve_rcm(steady_frames(12, 0.2), testing::trainer_board(),
                              Eigen::Isometry3d::Identity(), testing::test_camera(false));
  ASSERT_TRUE(fine.has_value()) << fine.error().message;
  EXPECT_NEAR(fine->base_p_rcm[0].z(), 0.55, 1e-12);
  EXPECT_EQ(fine->markers_used, 4);
}

TEST(CalibrationSessions, RcmSolveRefusesWhenTooFewFramesAgree) {
  auto frames = steady_frames(12, 0.2);
  for (int i = 0; i < 4; ++i) frames[static_cast<std::size_t>(i)].cam_T_board.translation().x() += 0.003 * (i + 1);
  const auto solved = solve_rcm(frames, testing::trainer_board(), Eigen::Isometry3d::Identity(),
                                testing::test_camera(false));
  ASSERT_FALSE(solved.has_value());
  EXPECT_TRUE(starts_with(solved.error().message, "only 8 of 12 frames agree on the board pose"))
      << solved.error().message;
}

// Exact eye-to-hand samples: gripper orientations spread by `spread_deg`.
std::vector<HandEyeSample> hand_eye_samples(int count, double spread_deg) {
  Eigen::Isometry3d base_T_cam = Eigen::Isometry3d::Identity();
  base_T_cam.translation() = Eigen::Vector3d{0.3, 0.0, 0.4};
  Eigen::Isometry3d gripper_T_target(Eigen::Translation3d(0.0, 0.01, 0.02));
  std::vector<HandEyeSample> samples;
  for (int i = 0; i < count; ++i) {
    const double a = deg(spread_deg) * (i % 4) / 3.0;
    const double b = deg(spread_deg) * ((i / 4) % 3) / 2.0 - deg(spread_deg) / 2.0;
    Eigen::Isometry3d cam_T_target = Eigen::Isometry3d::Identity();
    cam_T_target.linear() = (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
    cam_T_target.translation() = Eigen::Vector3d{0.01 * (i % 3), -0.01 * (i % 2), 0.09};
    HandEyeSample sample;
    sample.target.cam_T_board = cam_T_target;
    sample.target.points_used = 12;
    sample.target.rms_reprojection_px = 0.1;
    sample.base_T_gripper = base_T_cam * cam_T_target * gripper_T_target.inverse();
    samples.push_back(sample);
  }
  return samples;
}

TEST(CalibrationSessions, RegistrationRefusesTooFewPosesAndTooLittleRotation) {
  const auto camera = testing::test_camera(false);
  const auto few = solve_registration(hand_eye_samples(5, 40.0), camera);
  ASSERT_FALSE(few.has_value());
  EXPECT_EQ(few.error().message, "5 poses, 8 needed: move the tool to more poses");
  const auto flat = solve_registration(hand_eye_samples(12, 9.0), camera);
  ASSERT_FALSE(flat.has_value());
  EXPECT_TRUE(starts_with(flat.error().message, "rotation range ")) << flat.error().message;
  EXPECT_NE(flat.error().message.find("° under the 20.1° needed: turn the tool more between poses"),
            std::string::npos)
      << flat.error().message;
}

TEST(CalibrationSessions, RegistrationLeavesOutAPoseTheRobotGotWrong) {
  auto samples = hand_eye_samples(12, 40.0);
  samples[5].base_T_gripper.translation().x() += 0.006;  // the arm had not settled
  const auto solved = solve_registration(samples, testing::test_camera(false));
  ASSERT_TRUE(solved.has_value()) << solved.error().message;
  EXPECT_EQ(solved->poses_rejected, 1);
  EXPECT_EQ(solved->poses_used, 11);
  EXPECT_LT(solved->translation_spread, 1e-6);
  EXPECT_NEAR(solved->base_T_cam.translation().x(), 0.3, 1e-6);
  RegistrationRules strict;
  strict.max_translation_spread = 0.0005;
  samples[6].base_T_gripper.translation().y() += 0.001;  // and one a little off: over the rule
  const auto refused = solve_registration(samples, testing::test_camera(false), strict);
  ASSERT_FALSE(refused.has_value());
  EXPECT_TRUE(starts_with(refused.error().message, "translation spread ")) << refused.error().message;
  EXPECT_NE(refused.error().message.find(" over the 0.50 mm limit"), std::string::npos) << refused.error().message;
}

TEST(CalibrationSessions, VerdictNames) {
  EXPECT_EQ(to_string(FrameVerdict::kept), "kept");
  EXPECT_EQ(to_string(FrameVerdict::duplicate_view), "duplicate_view");
  EXPECT_EQ(to_string(FrameVerdict::inconsistent), "inconsistent");
}

}  // namespace
}  // namespace lapsurgie::calibration
