#pragma once
// The calibration maths on detections (OpenCV calib3d / aruco):
// intrinsics from ChArUco views, the trainer board's pose with outlier
// rejection over frames, ports → RCM in the base frame, and the eye-to-hand
// registration of the endoscope (cv::calibrateHandEye). Pure functions.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/calibration/detection.hpp"
#include "lapsurgie/calibration/results.hpp"
#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::calibration {

/// A target's pose in one image.
struct ViewPose {
  Eigen::Isometry3d cam_T_board = Eigen::Isometry3d::Identity();
  double rms_reprojection_px = 0.0;
  int points_used = 0;
  /// The correspondences the pose was solved from (the registration's
  /// residual reprojects them through the robot): marker ids (trainer
  /// board) or corner ids (ChArUco), and per point its board position and pixel.
  std::vector<int> ids;
  std::vector<Eigen::Vector3d> board_p_points;
  std::vector<Eigen::Vector2d> pixels;
};

/// cv::calibrateCameraCharuco over the views (each with ≥ 6 corners), the
/// principal point and focal lengths free, k1 k2 p1 p2 k3. Refuses with the
/// reason: too few views, too few corners, a failed solve.
Expected<IntrinsicsResult> solve_intrinsics(const std::vector<Detection>& views,
                                            const CharucoBoardSpec& board, int image_width,
                                            int image_height);

/// The trainer board's pose from the markers of one image (all markers at
/// once, cv::solvePnP then Levenberg–Marquardt refinement); refuses with
/// fewer than `min_markers` markers or a non-finite result.
Expected<ViewPose> trainer_board_pose(const Detection& detection, const TrainerBoardSpec& board,
                                      const CameraIntrinsics& intrinsics, int min_markers = 2);

/// The ChArUco target's pose from one image's corners (≥ 6).
Expected<ViewPose> charuco_pose(const Detection& detection, const CharucoBoardSpec& board,
                                const CameraIntrinsics& intrinsics);

struct RcmRules {
  int min_frames = 10;
  double max_rms_reprojection_px = 1.0;
  /// A frame whose board pose is farther than this from the median is an outlier.
  double outlier_translation = 0.002;   ///< m
  double outlier_rotation = 0.0087;     ///< rad (0.5°)
  /// m: the result is refused beyond it. A single frame's port deviates
  /// ≈ 0.3–0.6 mm at 0.55 m with sensor noise while their mean is within
  /// 0.2 mm; 1 mm matches the calibration files' rule (calibration_files.hpp).
  double max_port_spread = 0.001;
};

/// The ports in the base frame from N frames of a static trainer board seen
/// by the calibration camera at base_T_camera: poses far from the median are
/// rejected (counted), the rest averaged (rotation by the quaternion mean),
/// ports through the mean pose; refused with the reason when too few frames
/// remain, the reprojection error or the port spread is over its rule.
Expected<RcmResult> solve_rcm(const std::vector<ViewPose>& frames, const TrainerBoardSpec& board,
                              const Eigen::Isometry3d& base_T_camera,
                              const CameraIntrinsics& intrinsics, const RcmRules& rules = {});

/// One registration pose: where the robot says the tool is, and what the
/// endoscope saw of the target on it.
struct HandEyeSample {
  Eigen::Isometry3d base_T_gripper = Eigen::Isometry3d::Identity();
  ViewPose target;  ///< cam_T_target
};

struct RegistrationRules {
  int min_poses = 8;
  double min_rotation_range = 0.35;     ///< rad (20°) between the two most different orientations
  double max_rotation_spread = 0.0087;  ///< rad (0.5°)
  double max_translation_spread = 0.002;  ///< m
  double max_rms_reprojection_px = 2.0;
};

/// Eye-to-hand: base_T_cam from gripper poses and target views
/// (cv::calibrateHandEye with base→gripper inverses, Park's method), then
/// gripper_T_target, the residuals, and a second pass without poses whose
/// deviation exceeds three times the median. Refused with the reason.
Expected<RegistrationResult> solve_registration(const std::vector<HandEyeSample>& samples,
                                                const CameraIntrinsics& intrinsics,
                                                const RegistrationRules& rules = {});

}  // namespace lapsurgie::calibration
