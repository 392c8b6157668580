// The pose sets of the calibration images lapsurgie-sim writes: reached by
// the simulator's own instrument model with status ok, turned far enough for
// the registration, spread over the endoscope image for the intrinsics, and
// the tip target's ChArUco corners found in every rendered view.
#include <gtest/gtest.h>

#include <memory>
#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>

#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/sim/calibration_targets.hpp"
#include "lapsurgie/sim/calibration_views.hpp"
#include "lapsurgie/sim/endoscope_renderer.hpp"

namespace lapsurgie::sim {
namespace {

using teleop::Arm;

struct Found {
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
};

class CalibrationViews : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    box_ = std::make_shared<const TrainerBox>(shipped_trainer_box());
    auto created = CalibrationScenes::create(box_, kinematics::shipped_profile());
    ASSERT_TRUE(created) << created.error().message;
    scenes_ = std::make_unique<CalibrationScenes>(std::move(created).value());
  }
  static void TearDownTestSuite() {
    scenes_.reset();
    box_.reset();
  }

  // The ChArUco corners in the left eye of the endoscope.
  static Found charuco_corners(const SceneSnapshot& scene) {
    static EndoscopeRenderer renderer(kDefaultStereoCamera, {}, {Viewpoint::endoscope, true});
    static I420Image image(renderer.image_width(), renderer.image_height());
    EXPECT_TRUE(renderer.render(scene, image.view()));
    const video::I420View v = image.view();
    const cv::Mat grey(v.height, kDefaultStereoCamera.eye_width, CV_8UC1, v.y,
                       static_cast<std::size_t>(v.y_stride));
    const calibration::CharucoBoardSpec& spec = simulated_tip_target();
    const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
    const auto board = cv::aruco::CharucoBoard::create(
        spec.squares_x, spec.squares_y, static_cast<float>(spec.square_length),
        static_cast<float>(spec.marker_length), dictionary);
    std::vector<std::vector<cv::Point2f>> markers;
    std::vector<int> ids;
    cv::aruco::detectMarkers(grey, dictionary, markers, ids);
    Found found;
    if (!ids.empty()) {
      cv::aruco::interpolateCornersCharuco(markers, ids, grey, board, found.corners, found.ids);
    }
    return found;
  }

  static std::shared_ptr<const TrainerBox> box_;
  static std::unique_ptr<CalibrationScenes> scenes_;
};

std::shared_ptr<const TrainerBox> CalibrationViews::box_;
std::unique_ptr<CalibrationScenes> CalibrationViews::scenes_;

TEST_F(CalibrationViews, RegistrationPosesAreReachedTurnFarEnoughAndShowTheTarget) {
  const auto targets = registration_tip_targets(*box_);
  const std::vector<PosedScene> posed = scenes_->right_arm_at(targets);
  EXPECT_EQ(posed.size(), targets.size()) << "every registration pose is reachable";
  ASSERT_GE(posed.size(), 12u);
  double widest = 0.0;
  for (std::size_t i = 0; i < posed.size(); ++i) {
    SCOPED_TRACE("pose " + std::to_string(i));
    // The gripper pose is the forward map's answer for the commanded wrist.
    const auto& profile = kinematics::shipped_profile();
    const auto chain = kinematics::forward_map(
        profile, kinematics::handle_from_ee(profile, posed[i].base_T_ee), box_->port(Arm::right));
    ASSERT_TRUE(chain.ok());
    EXPECT_TRUE(chain.base_T_tt.isApprox(posed[i].base_T_gripper, 1e-12));
    EXPECT_TRUE(posed[i].scene.arm(Arm::right).base_T_tt.isApprox(posed[i].base_T_gripper, 1e-12));
    for (std::size_t j = 0; j < i; ++j) {
      widest = std::max(widest, Eigen::AngleAxisd(posed[i].base_T_gripper.linear().transpose() *
                                                  posed[j].base_T_gripper.linear())
                                    .angle());
    }
    const Found found = charuco_corners(posed[i].scene);
    EXPECT_GE(found.ids.size(), 10u) << "of 12 corners";
  }
  EXPECT_GE(widest * 180.0 / 3.14159265358979, 30.0);
}

TEST_F(CalibrationViews, IntrinsicsViewsSpreadTheCornersOverTheImage) {
  const std::vector<PosedScene> posed = scenes_->right_arm_at(intrinsics_tip_targets(*box_));
  ASSERT_GE(posed.size(), 20u);
  constexpr int kColumns = 8;
  constexpr int kRows = 6;
  std::vector<bool> cells(kColumns * kRows, false);
  int views_with_corners = 0;
  for (std::size_t i = 0; i < posed.size(); ++i) {
    const Found found = charuco_corners(posed[i].scene);
    if (found.ids.size() >= 6) ++views_with_corners;
    for (const cv::Point2f& p : found.corners) {
      const int column = std::clamp(static_cast<int>(p.x * kColumns / kDefaultStereoCamera.eye_width), 0, kColumns - 1);
      const int row = std::clamp(static_cast<int>(p.y * kRows / kDefaultStereoCamera.eye_height), 0, kRows - 1);
      cells[static_cast<std::size_t>(row * kColumns + column)] = true;
    }
  }
  EXPECT_GE(views_with_corners, 20);
  const double coverage = static_cast<double>(std::count(cells.begin(), cells.end(), true)) /
                          static_cast<double>(cells.size());
  EXPECT_GE(coverage, 0.5) << "of the image's 8×6 cells hold corners";
}

TEST_F(CalibrationViews, TheLeftArmIsParkedOutOfTheEndoscopesView) {
  const auto posed = scenes_->right_arm_at(box_->neutral_tip(Arm::right));
  ASSERT_TRUE(posed) << posed.error().message;
  const Eigen::Vector3d tip = posed->scene.arm(Arm::left).base_T_tt.translation();
  const Eigen::Vector3d cam_p = box_->base_T_cam.inverse() * tip;
  const bool in_view = cam_p.z() > 0.0 &&
                       std::abs(cam_p.x() / cam_p.z()) < std::tan(0.5 * kDefaultStereoCamera.horizontal_fov());
  EXPECT_FALSE(in_view) << "left tip at " << tip.transpose();
}

}  // namespace
}  // namespace lapsurgie::sim
