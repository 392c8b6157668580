#pragma once
// The console configuration's "calibration" section (resources/config/README.md):
// where the calibration files are, how old they may be, the targets, and
// the two cameras the wizards use — the calibration camera (fixed, its pose
// in the base frame known from its mount, factory intrinsics unless
// intrinsics-calibration_camera.json says better) and the endoscope's
// nominal intrinsics (unless intrinsics-endoscope.json says better).
//
//   "calibration": {
//     "directory": "",                 // "" = the user's data directory; else relative to the config file
//     "max_age_h": 24,                 // (0, 8760] h: older calibrations are not used
//     "trainer_board": "shipped",      // board file (relative to the config file) or "shipped"
//     "charuco_target": "shipped",
//     "calibration_camera": {"base_T_cam": POSE, "video_port": 5602, "intrinsics": INTRINSICS},
//     "endoscope_intrinsics": INTRINSICS
//   }
//   INTRINSICS = {"size_px": [w, h], "focal_length_px": [fx, fy],
//                 "principal_point_px": [cx, cy], "distortion": [k1, k2, p1, p2, k3]}

#include <Eigen/Geometry>
#include <filesystem>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/calibration/image.hpp"
#include "lapsurgie/teleop/rcm_calibration.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::calibration {

struct CalibrationConfig {
  bool present = false;                 ///< the section was in the file
  std::filesystem::path directory;      ///< resolved; empty = the user's data directory
  double max_age = 24.0 * 3600.0;       ///< s
  TrainerBoardSpec trainer_board;
  CharucoBoardSpec charuco_target;
  Eigen::Isometry3d base_T_calibration_camera = Eigen::Isometry3d::Identity();
  int calibration_camera_port = 5602;   ///< UDP port of its RTP/H.264 stream
  CameraIntrinsics calibration_camera_intrinsics;  ///< factory values (left eye)
  CameraIntrinsics endoscope_intrinsics;           ///< nominal (left eye)
};

/// Reads the section (throws io::rules::Refusal naming the key, like the
/// rest of the configuration). Board files are read relative to base_dir.
CalibrationConfig read_calibration_config(const nlohmann::json& object, const std::string& path,
                                          const std::filesystem::path& base_dir);

/// The section the shipped configuration would have (shipped boards, the
/// simulator's cameras); used when a file has none.
CalibrationConfig default_calibration_config();

/// The loop's view of one arm from a judged calibration directory: the
/// calibrated port, or "no valid RCM calibration: <why>".
teleop::RcmCalibration rcm_calibration_for(const CalibrationSet& set, teleop::Arm arm);

}  // namespace lapsurgie::calibration
