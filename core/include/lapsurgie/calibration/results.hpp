#pragma once
// The results of the three calibrations. Each carries its residuals, the
// inputs it used and when it was made, so a file written from it can be
// judged later (calibration_files.hpp) without the images.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "lapsurgie/calibration/image.hpp"
#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::calibration {

/// Wall-clock time of a calibration: Unix time in ms (UTC).
using UnixMillis = std::int64_t;

/// ISO 8601 UTC with milliseconds, "2026-12-15T03:04:05.678Z".
std::string format_utc(UnixMillis time);
/// The inverse of format_utc (accepts "…Z" with 0 or 3 fraction digits).
Expected<UnixMillis> parse_utc(std::string_view text);

struct IntrinsicsResult {
  std::string camera;                 ///< which camera: "endoscope", "calibration_camera", …
  CameraIntrinsics intrinsics;
  double rms_reprojection_px = 0.0;   ///< over every corner of every frame used
  double max_frame_rms_px = 0.0;      ///< the worst frame's RMS
  std::array<double, 4> stddev_px{};  ///< standard deviations of fx, fy, cx, cy (OpenCV's estimate)
  int frames_used = 0;
  int corners_used = 0;
  double coverage = 0.0;              ///< fraction of the image's 8×6 cells that held corners
  std::string board;                  ///< the board definition's source
  std::vector<std::string> inputs;    ///< frame names (files or "capture 3")
  UnixMillis time = 0;
};

struct RcmResult {
  std::array<Eigen::Vector3d, 2> base_p_rcm{};   ///< by teleop::index_of(arm), m
  /// Largest distance of a frame's port from the mean, per arm, m.
  std::array<double, 2> port_spread{};
  double board_rotation_spread = 0.0;  ///< largest angle of a frame's board pose from the mean, rad
  double board_translation_spread = 0.0;  ///< m
  double rms_reprojection_px = 0.0;    ///< markers' corners over the frames used
  int frames_used = 0;
  int frames_rejected = 0;             ///< outliers left out (inconsistent poses)
  int markers_used = 0;                ///< distinct marker ids seen in the frames used
  Eigen::Isometry3d base_T_board = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d base_T_camera = Eigen::Isometry3d::Identity();  ///< the calibration camera's pose used
  CameraIntrinsics intrinsics;         ///< of the calibration camera
  std::string board;
  std::vector<std::string> inputs;
  UnixMillis time = 0;
};

struct RegistrationResult {
  Eigen::Isometry3d base_T_cam = Eigen::Isometry3d::Identity();      ///< the endoscope's optical frame
  Eigen::Isometry3d gripper_T_target = Eigen::Isometry3d::Identity();  ///< target on the tool
  /// Consistency over the poses used: base_T_target seen through the camera
  /// against through the robot, largest deviation from their mean.
  double rotation_spread = 0.0;        ///< rad
  double translation_spread = 0.0;     ///< m
  double rms_reprojection_px = 0.0;    ///< the target's corners through base_T_cam and the robot poses
  double rotation_range = 0.0;         ///< largest angle between two gripper orientations used, rad
  int poses_used = 0;
  int poses_rejected = 0;
  std::string method = "park";         ///< cv::calibrateHandEye method
  std::string board;
  CameraIntrinsics intrinsics;         ///< of the endoscope (left eye)
  std::vector<std::string> inputs;
  UnixMillis time = 0;
};

}  // namespace lapsurgie::calibration
