// The calibration targets as the simulator renders them: the calibration
// camera sees all trainer-board markers on the lid, and their pose gives the
// trainer box's ports within 1 mm; the endoscope sees the ChArUco target on
// the right tip with all its corners, at the pose the mount says; nothing
// below the opaque lid shows from outside. Detection with OpenCV's aruco
// directly (as the calibration library does), on the left eye's Y plane.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cstdio>
#include <memory>
#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/sim/calibration_targets.hpp"
#include "lapsurgie/sim/calibration_views.hpp"
#include "lapsurgie/sim/endoscope_renderer.hpp"

namespace lapsurgie::sim {
namespace {

using teleop::Arm;

std::shared_ptr<const TrainerBox> box() {
  static const auto shared = std::make_shared<const TrainerBox>(shipped_trainer_box());
  return shared;
}

const CalibrationScenes& scenes() {
  static const CalibrationScenes made = [] {
    auto created = CalibrationScenes::create(box(), kinematics::shipped_profile());
    if (!created) throw std::runtime_error(created.error().message);
    return std::move(created).value();
  }();
  return made;
}

// Renders and returns the left eye's grey (Y) pixels, with the render time.
cv::Mat left_grey(EndoscopeRenderer& renderer, I420Image& image, const SceneSnapshot& scene,
                  double* render_ms = nullptr) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_TRUE(renderer.render(scene, image.view()));
  if (render_ms != nullptr) {
    *render_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  const video::I420View v = image.view();
  return cv::Mat(v.height, renderer.camera().eye_width, CV_8UC1, v.y,
                 static_cast<std::size_t>(v.y_stride))
      .clone();
}

cv::Mat camera_matrix(const StereoCamera& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}

cv::Ptr<cv::aruco::Dictionary> dictionary() {
  return cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
}

Eigen::Isometry3d pose_of(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rotation;
  cv::cv2eigen(r, rotation);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = rotation;
  out.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return out;
}

double angle_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

TEST(SimCalibrationCamera, SeesAllLidMarkersAndTheirPoseGivesThePortsWithin1mm) {
  const CalibrationCamera& calibration = box()->calibration_camera;
  EndoscopeRenderer renderer(calibration.camera, {}, {Viewpoint::calibration_camera, false});
  I420Image image(renderer.image_width(), renderer.image_height());
  double render_ms = 0.0;
  const cv::Mat grey = left_grey(renderer, image, scenes().neutral(), &render_ms);
  left_grey(renderer, image, scenes().neutral(), &render_ms);  // warm: buffers sized
  std::printf("calibration camera: %.2f ms per stereo frame, %llu polygons\n", render_ms,
              static_cast<unsigned long long>(renderer.last_polygon_count()));

  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  const auto parameters = cv::aruco::DetectorParameters::create();
  parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  cv::aruco::detectMarkers(grey, dictionary(), corners, ids, parameters);
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<int>{10, 11, 12, 13, 14, 15, 16, 17}));

  const calibration::TrainerBoardSpec& board = simulated_trainer_board();
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> pixels;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const calibration::BoardMarker* marker = nullptr;
    for (const auto& m : board.markers) {
      if (m.id == ids[i]) marker = &m;
    }
    ASSERT_NE(marker, nullptr) << ids[i];
    const auto c = marker_corners(*marker);
    for (std::size_t k = 0; k < 4; ++k) {
      object.emplace_back(c[k].x(), c[k].y(), c[k].z());
      pixels.emplace_back(corners[i][k].x, corners[i][k].y);
    }
  }
  cv::Mat rvec;
  cv::Mat tvec;
  ASSERT_TRUE(cv::solvePnP(object, pixels, camera_matrix(calibration.camera), cv::noArray(), rvec,
                           tvec, false, cv::SOLVEPNP_IPPE));
  std::vector<cv::Point2d> reprojected;
  cv::projectPoints(object, rvec, tvec, camera_matrix(calibration.camera), cv::noArray(),
                    reprojected);
  double worst_px = 0.0;
  cv::Point2d mean_px(0, 0);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    worst_px = std::max(worst_px, cv::norm(pixels[i] - reprojected[i]));
    mean_px += (pixels[i] - reprojected[i]) * (1.0 / static_cast<double>(pixels.size()));
  }
  std::vector<cv::Point2d> truth_px;
  {
    const Eigen::Isometry3d cam_T_board = calibration.base_T_cam.inverse() * box()->base_T_board;
    double worst_truth = 0.0;
    cv::Point2d mean_truth(0, 0);
    for (std::size_t i = 0; i < object.size(); ++i) {
      const Eigen::Vector2d t = calibration.camera.project(cam_T_board * Eigen::Vector3d(object[i].x, object[i].y, object[i].z));
      const cv::Point2d d = pixels[i] - cv::Point2d(t.x(), t.y());
      worst_truth = std::max(worst_truth, cv::norm(d));
      mean_truth += d * (1.0 / static_cast<double>(object.size()));
    }
    std::printf("reprojection worst %.3f mean (%.3f, %.3f); against truth worst %.3f mean (%.3f, %.3f)\n", worst_px, mean_px.x, mean_px.y, worst_truth, mean_truth.x, mean_truth.y);
  }
  EXPECT_LT(worst_px, 0.5) << "the markers are where the camera model puts them";
  const Eigen::Isometry3d base_T_board = calibration.base_T_cam * pose_of(rvec, tvec);
  for (Arm arm : teleop::kArms) {
    const Eigen::Vector3d port = base_T_board * board.port(arm);
    EXPECT_LT((port - box()->port(arm)).norm(), 0.001)
        << teleop::to_string(arm) << " port at " << port.transpose();
  }
}

TEST(SimCalibrationCamera, NothingBelowTheOpaqueLidShows) {
  const CalibrationCamera& calibration = box()->calibration_camera;
  EndoscopeRenderer renderer(calibration.camera, {}, {Viewpoint::calibration_camera, false});
  I420Image image(renderer.image_width(), renderer.image_height());
  const cv::Mat grey = left_grey(renderer, image, scenes().neutral());
  const auto pixel_of = [&](const Eigen::Vector3d& base_p) {
    const Eigen::Vector2d px = calibration.camera.project(calibration.base_T_cam.inverse() * base_p);
    return grey.at<std::uint8_t>(static_cast<int>(std::lround(px.y())),
                                 static_cast<int>(std::lround(px.x())));
  };
  const int lid = pixel_of(box()->base_p_top_center + Eigen::Vector3d(-0.05, 0.0, 0.0));
  for (Arm arm : teleop::kArms) {
    EXPECT_EQ(pixel_of(scenes().neutral().arm(arm).base_T_tt.translation()), lid)
        << teleop::to_string(arm) << " tip is under the lid";
  }
  EXPECT_GT(lid, 150) << "a light lid";
  const int port = pixel_of(box()->port(Arm::left) + Eigen::Vector3d(-0.006, 0.0, 0.0));
  EXPECT_LT(port, 80) << "the port is a dark disc";
}

TEST(SimTipTarget, EndoscopeSeesAllItsCharucoCornersAtTheMountedPose) {
  const StereoCamera& camera = kDefaultStereoCamera;
  EndoscopeRenderer renderer(camera, {}, {Viewpoint::endoscope, true});
  I420Image image(renderer.image_width(), renderer.image_height());
  const auto posed = scenes().right_arm_at(box()->neutral_tip(Arm::right));
  ASSERT_TRUE(posed) << posed.error().message;
  const cv::Mat grey = left_grey(renderer, image, posed->scene);

  const calibration::CharucoBoardSpec& spec = simulated_tip_target();
  const auto board = cv::aruco::CharucoBoard::create(
      spec.squares_x, spec.squares_y, static_cast<float>(spec.square_length),
      static_cast<float>(spec.marker_length), dictionary());
  std::vector<std::vector<cv::Point2f>> markers;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, dictionary(), markers, ids);
  EXPECT_EQ(static_cast<int>(ids.size()), spec.marker_count());
  std::vector<cv::Point2f> corners;
  std::vector<int> corner_ids;
  const cv::Mat k = camera_matrix(camera);
  cv::aruco::interpolateCornersCharuco(markers, ids, grey, board, corners, corner_ids, k);
  EXPECT_EQ(static_cast<int>(corner_ids.size()), spec.corner_count());
  cv::Mat rvec;
  cv::Mat tvec;
  ASSERT_TRUE(cv::aruco::estimatePoseCharucoBoard(corners, corner_ids, board, k, cv::noArray(),
                                                  rvec, tvec));
  const Eigen::Isometry3d seen = box()->base_T_cam * pose_of(rvec, tvec);
  const Eigen::Isometry3d truth = base_T_tip_target(*box(), posed->base_T_gripper);
  EXPECT_LT((seen.translation() - truth.translation()).norm(), 0.0005);
  EXPECT_LT(angle_between(seen, truth), 0.5 * 3.14159265358979 / 180.0);
  // Facing the lens at the neutral pose: the printed side towards the endoscope.
  const Eigen::Vector3d centre =
      truth * Eigen::Vector3d(0.5 * spec.squares_x * spec.square_length,
                              0.5 * spec.squares_y * spec.square_length, 0.0);
  const Eigen::Vector3d to_lens = (box()->base_T_cam.translation() - centre).normalized();
  EXPECT_GT((truth.linear() * charuco_printed_side(spec)).dot(to_lens), 0.99);
}

TEST(SimTipTarget, IsDrawnOnlyWhenAsked) {
  EndoscopeRenderer renderer(kDefaultStereoCamera);
  I420Image image(renderer.image_width(), renderer.image_height());
  const auto posed = scenes().right_arm_at(box()->neutral_tip(Arm::right));
  ASSERT_TRUE(posed);
  const cv::Mat grey = left_grey(renderer, image, posed->scene);
  std::vector<std::vector<cv::Point2f>> markers;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, dictionary(), markers, ids);
  EXPECT_TRUE(ids.empty());
}

}  // namespace
}  // namespace lapsurgie::sim
