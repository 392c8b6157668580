#pragma once
// Calibration results with awkward numbers (more digits than the files keep,
// rotations off every axis) for the file tests.

#include <Eigen/Geometry>

#include "lapsurgie/calibration/results.hpp"

namespace lapsurgie::calibration::calibration_fixtures {

// 2026-03-01T10:00:00.250Z
inline constexpr UnixMillis kSampleTime = 1772359200250;

inline CameraIntrinsics sample_camera() {
  CameraIntrinsics camera;
  camera.width = 1280;
  camera.height = 720;
  camera.fx = 914.1234567891;
  camera.fy = 913.9876543219;
  camera.cx = 639.4999999;
  camera.cy = 359.7123456789;
  camera.distortion = {-0.123456789012345, 0.0456789, 1.5e-4, -2.25e-4, 0.001};
  return camera;
}

inline Eigen::Isometry3d sample_pose(double angle, const Eigen::Vector3d& p) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  pose.translation() = p;
  return pose;
}

inline IntrinsicsResult sample_intrinsics() {
  IntrinsicsResult result;
  result.camera = "endoscope";
  result.intrinsics = sample_camera();
  result.rms_reprojection_px = 0.21234567891;
  result.max_frame_rms_px = 0.4;
  result.stddev_px = {0.51, 0.49, 0.3333333333, 0.25};
  result.frames_used = 18;
  result.corners_used = 216;
  result.coverage = 2.0 / 3.0;
  result.board = "shipped charuco-target.json";
  result.inputs = {"view-00.png", "view-01.png", "capture 3"};
  result.time = kSampleTime;
  return result;
}

inline RcmResult sample_rcm() {
  RcmResult result;
  result.base_p_rcm = {Eigen::Vector3d(0.3500001234567, 0.060000123, -0.1000004),
                       Eigen::Vector3d(0.35, -0.06, -0.1)};
  result.port_spread = {0.0001234567891, 0.0003125};
  result.board_rotation_spread = 0.001234567;
  result.board_translation_spread = 0.000456789123;
  result.rms_reprojection_px = 0.3456789;
  result.frames_used = 11;
  result.frames_rejected = 1;
  result.markers_used = 8;
  result.base_T_board = sample_pose(0.0123456789, Eigen::Vector3d(0.35, 0.0000001, -0.1));
  result.base_T_camera = sample_pose(2.5, Eigen::Vector3d(0.1, 0.0, 0.3));
  result.intrinsics = sample_camera();
  result.board = "shipped trainer-board.json";
  result.inputs = {"lid-00.png", "lid-01.png"};
  result.time = kSampleTime;
  return result;
}

inline RegistrationResult sample_registration() {
  RegistrationResult result;
  result.base_T_cam = sample_pose(3.0, Eigen::Vector3d(0.298693, 0.0025, -0.114943));  // where the shipped endoscope is
  result.gripper_T_target = sample_pose(-0.7, Eigen::Vector3d(0.012, -0.001, 0.0005));
  result.rotation_spread = 0.00234;
  result.translation_spread = 0.000789123456;
  result.rms_reprojection_px = 0.8765;
  result.rotation_range = 0.61;
  result.poses_used = 12;
  result.poses_rejected = 2;
  result.method = "park";
  result.board = "shipped charuco-target.json";
  result.intrinsics = sample_camera();
  result.inputs = {"pose-00.png"};
  result.time = kSampleTime;
  return result;
}

}  // namespace lapsurgie::calibration::calibration_fixtures
