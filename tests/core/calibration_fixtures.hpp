#pragma once
// Shared by the calibration tests: the test camera (1280×720, fx ≈ 914, with
// and without lens distortion), the test boards and poses looking at them.

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/calibration/image.hpp"

namespace lapsurgie::calibration::testing {

inline constexpr double kPi = 3.14159265358979323846;
inline double deg(double degrees) { return degrees * kPi / 180.0; }

inline CameraIntrinsics test_camera(bool distorted) {
  CameraIntrinsics camera;
  camera.width = 1280;
  camera.height = 720;
  camera.fx = 914.0;
  camera.fy = 912.0;
  camera.cx = 642.5;
  camera.cy = 357.0;
  if (distorted) camera.distortion = {-0.1, 0.02, 0.001, -0.001, 0.0};
  return camera;
}

/// A smaller camera for figures that do not need 1280×720 (same field of view).
inline CameraIntrinsics small_camera() {
  CameraIntrinsics camera;
  camera.width = 640;
  camera.height = 360;
  camera.fx = 457.0;
  camera.fy = 457.0;
  camera.cx = 320.0;
  camera.cy = 180.0;
  return camera;
}

/// The intrinsics board: 9×6 squares of 30 mm, 22 mm markers.
inline CharucoBoardSpec intrinsics_board() {
  CharucoBoardSpec board;
  board.source = "test intrinsics board";
  board.squares_x = 9;
  board.squares_y = 6;
  board.square_length = 0.030;
  board.marker_length = 0.022;
  return board;
}

/// The registration target: 5×4 squares of 6 mm, 4.5 mm markers, ids from 20.
inline CharucoBoardSpec wrist_target() {
  CharucoBoardSpec board;
  board.source = "test wrist target";
  board.squares_x = 5;
  board.squares_y = 4;
  board.square_length = 0.006;
  board.marker_length = 0.0045;
  board.first_marker_id = 20;
  return board;
}

/// DICT_4X4_50 ids 10…17, 30 mm markers around the ports (0, ±60, 0) mm.
inline TrainerBoardSpec trainer_board() {
  TrainerBoardSpec board;
  board.source = "test trainer board";
  const double centres[8][2] = {{-100, -105}, {0, -105}, {100, -105}, {-100, 105},
                                {0, 105},     {100, 105}, {-100, 0},  {100, 0}};
  for (int i = 0; i < 8; ++i) {
    BoardMarker marker;
    marker.id = 10 + i;
    marker.size = 0.030;
    marker.board_p_center = {centres[i][0] / 1000.0, centres[i][1] / 1000.0};
    marker.rotation = i == 7 ? deg(90.0) : 0.0;
    board.markers.push_back(marker);
  }
  board.board_p_port[teleop::index_of(teleop::Arm::left)] = {0.0, 0.060, 0.0};
  board.board_p_port[teleop::index_of(teleop::Arm::right)] = {0.0, -0.060, 0.0};
  return board;
}

/// The pose of a camera at `eye` looking at `target` (both in the board
/// frame), image x along the board's x as far as the view allows, as cam_T_board.
/// `board_faces_camera`: the board's z axis points away from the camera.
inline Eigen::Isometry3d looking_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                    const Eigen::Vector3d& image_down_hint) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = image_down_hint.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d board_T_cam = Eigen::Isometry3d::Identity();
  board_T_cam.linear().col(0) = x;
  board_T_cam.linear().col(1) = y;
  board_T_cam.linear().col(2) = z;
  board_T_cam.translation() = eye;
  return board_T_cam.inverse();
}

}  // namespace lapsurgie::calibration::testing
