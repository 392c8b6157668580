// Eye-to-hand registration of the endoscope (solvers.hpp). With the robot's
// base→gripper transforms in place of gripper→base, cv::calibrateHandEye
// returns the camera's pose in the base frame.
#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "calibration/opencv_bridge.hpp"
#include "calibration/pose_statistics.hpp"
#include "lapsurgie/calibration/solvers.hpp"

namespace lapsurgie::calibration {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

std::string fixed(double value, int digits, const char* unit) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << value << unit;
  return text.str();
}

struct Solve {
  RegistrationResult result;
  std::vector<double> rotation_error;     // per sample, rad
  std::vector<double> translation_error;  // per sample, m
};

Expected<Solve> solve_once(const std::vector<HandEyeSample>& samples,
                           const CameraIntrinsics& intrinsics) {
  std::vector<cv::Mat> r_base2gripper;
  std::vector<cv::Mat> t_base2gripper;
  std::vector<cv::Mat> r_target2cam;
  std::vector<cv::Mat> t_target2cam;
  for (const auto& sample : samples) {
    cv::Mat rvec;
    cv::Mat tvec;
    cv::Mat rotation;
    detail::rvec_tvec_of(sample.base_T_gripper.inverse(), rvec, tvec);
    cv::Rodrigues(rvec, rotation);
    r_base2gripper.push_back(rotation.clone());
    t_base2gripper.push_back(tvec.clone());
    detail::rvec_tvec_of(sample.target.cam_T_board, rvec, tvec);
    cv::Rodrigues(rvec, rotation);
    r_target2cam.push_back(rotation.clone());
    t_target2cam.push_back(tvec.clone());
  }
  cv::Mat r_cam2base;
  cv::Mat t_cam2base;
  try {
    cv::calibrateHandEye(r_base2gripper, t_base2gripper, r_target2cam, t_target2cam, r_cam2base,
                         t_cam2base, cv::CALIB_HAND_EYE_PARK);
  } catch (const cv::Exception& failure) {
    return Error{std::string("the hand–eye solve failed: ") + failure.what()};
  }
  cv::Mat rvec;
  cv::Rodrigues(r_cam2base, rvec);
  Solve solve;
  RegistrationResult& result = solve.result;
  result.base_T_cam = detail::pose_from(rvec, t_cam2base);
  if (!detail::is_finite(result.base_T_cam)) return Error{"the hand–eye solve gave no finite pose"};

  std::vector<Eigen::Isometry3d> gripper_T_target;
  for (const auto& sample : samples) {
    gripper_T_target.push_back(sample.base_T_gripper.inverse() * result.base_T_cam *
                               sample.target.cam_T_board);
  }
  result.gripper_T_target = detail::mean_pose(gripper_T_target);

  double squares = 0.0;
  int points = 0;
  for (const auto& sample : samples) {
    const Eigen::Isometry3d via_camera = result.base_T_cam * sample.target.cam_T_board;
    const Eigen::Isometry3d via_robot = sample.base_T_gripper * result.gripper_T_target;
    solve.rotation_error.push_back(detail::angle_between(via_camera.linear(), via_robot.linear()));
    solve.translation_error.push_back((via_camera.translation() - via_robot.translation()).norm());
    const Eigen::Isometry3d cam_T_target = result.base_T_cam.inverse() * via_robot;
    if (sample.target.pixels.empty()) {
      // No correspondences kept: the view's own residual is the best known.
      squares += sample.target.rms_reprojection_px * sample.target.rms_reprojection_px *
                 sample.target.points_used;
      points += sample.target.points_used;
      continue;
    }
    std::vector<Eigen::Vector3d> cam_p;
    for (const auto& p : sample.target.board_p_points) cam_p.push_back(cam_T_target * p);
    const auto predicted = project_points(intrinsics, cam_p);
    for (std::size_t i = 0; i < predicted.size() && i < sample.target.pixels.size(); ++i) {
      squares += (predicted[i] - sample.target.pixels[i]).squaredNorm();
      ++points;
    }
  }
  result.rotation_spread = *std::max_element(solve.rotation_error.begin(), solve.rotation_error.end());
  result.translation_spread =
      *std::max_element(solve.translation_error.begin(), solve.translation_error.end());
  result.rms_reprojection_px = points > 0 ? std::sqrt(squares / points) : 0.0;
  if (!std::isfinite(result.rms_reprojection_px)) result.rms_reprojection_px = 1e9;
  result.poses_used = static_cast<int>(samples.size());
  return solve;
}

}  // namespace

Expected<RegistrationResult> solve_registration(const std::vector<HandEyeSample>& samples,
                                                const CameraIntrinsics& intrinsics,
                                                const RegistrationRules& rules) {
  if (const std::string why = find_intrinsics_violation(intrinsics); !why.empty()) {
    return Error{"endoscope intrinsics unusable: " + why};
  }
  const int needed = std::max(rules.min_poses, 3);  // calibrateHandEye needs three
  if (static_cast<int>(samples.size()) < needed) {
    std::ostringstream why;
    why << samples.size() << " poses, " << needed << " needed: move the tool to more poses";
    return Error{why.str()};
  }
  std::vector<Eigen::Isometry3d> grippers;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!detail::is_finite(samples[i].base_T_gripper) || !detail::is_finite(samples[i].target.cam_T_board)) {
      return Error{"pose " + std::to_string(i + 1) + " is not finite"};
    }
    grippers.push_back(samples[i].base_T_gripper);
  }
  const double range = detail::rotation_range(grippers);
  if (range < rules.min_rotation_range) {
    return Error{"rotation range " + fixed(range * kDeg, 1, "°") + " under the " +
                 fixed(rules.min_rotation_range * kDeg, 1, "°") +
                 " needed: turn the tool more between poses"};
  }
  auto first = solve_once(samples, intrinsics);
  if (!first) return first.error();
  Solve solve = std::move(first).value();

  // Second pass without the poses far off the others (three medians, and
  // more than a quarter of the rule, so that noise alone rejects nothing).
  std::vector<double> deviation;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    deviation.push_back(std::max(solve.rotation_error[i] / rules.max_rotation_spread,
                                 solve.translation_error[i] / rules.max_translation_spread));
  }
  const double typical = detail::median(deviation);
  std::vector<HandEyeSample> inliers;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (deviation[i] <= 3.0 * typical || deviation[i] <= 0.25) inliers.push_back(samples[i]);
  }
  int rejected = 0;
  if (inliers.size() < samples.size() && static_cast<int>(inliers.size()) >= needed) {
    auto second = solve_once(inliers, intrinsics);
    if (second) {
      solve = std::move(second).value();
      rejected = static_cast<int>(samples.size() - inliers.size());
    }
  }
  RegistrationResult result = solve.result;
  result.poses_rejected = rejected;
  result.rotation_range = range;
  result.method = "park";
  result.intrinsics = intrinsics;

  if (result.rotation_spread > rules.max_rotation_spread) {
    return Error{"rotation spread " + fixed(result.rotation_spread * kDeg, 2, "°") + " over the " +
                 fixed(rules.max_rotation_spread * kDeg, 2, "°") +
                 " limit: keep the tool still at each capture, check the RCM calibration"};
  }
  if (result.translation_spread > rules.max_translation_spread) {
    return Error{"translation spread " + fixed(result.translation_spread * 1000.0, 2, " mm") +
                 " over the " + fixed(rules.max_translation_spread * 1000.0, 2, " mm") +
                 " limit: keep the tool still at each capture, check the RCM calibration"};
  }
  if (result.rms_reprojection_px > rules.max_rms_reprojection_px) {
    return Error{"residual " + fixed(result.rms_reprojection_px, 2, " px") + " over the " +
                 fixed(rules.max_rms_reprojection_px, 2, " px") +
                 " limit: check the endoscope intrinsics and the target definition"};
  }
  return result;
}

}  // namespace lapsurgie::calibration
