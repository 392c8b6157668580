#pragma once
// The inputs lapsurgie-calib reads besides the images (and that tests and
// tools may write): the camera's intrinsics, the calibration camera's pose
// and the robot's poses for registration. Refusals name the file, the
// dotted key (and the line) and the rule.

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "lapsurgie/calibration/image.hpp"
#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/sim/stereo_camera.hpp"

namespace lapsurgie::calibration {

/// A simulated stereo camera's left eye as intrinsics (no distortion).
CameraIntrinsics left_eye_intrinsics(const sim::StereoCamera& camera);

/// An intrinsics calibration document (kind lapsurgie.calibration.intrinsics)
/// or a simulator stereo camera file (sim/stereo_camera.hpp: its left eye, no
/// distortion), told apart by the "kind" key.
Expected<CameraIntrinsics> parse_camera_intrinsics(std::string_view json_text, std::string_view source);
Expected<CameraIntrinsics> load_camera_intrinsics(const std::filesystem::path& file);

/// {"note"?, "base_T_cam": {"p": [x, y, z] m, "q": [x, y, z, w]}}: the
/// calibration camera's optical frame in the base frame.
Expected<Eigen::Isometry3d> parse_camera_pose(std::string_view json_text, std::string_view source);
Expected<Eigen::Isometry3d> load_camera_pose(const std::filesystem::path& file);

/// One registration pose: the image's file name (no directory) and where the
/// robot said the target's tool was.
struct GripperPose {
  std::string image;
  Eigen::Isometry3d base_T_gripper = Eigen::Isometry3d::Identity();
};

/// JSON lines {"image": "name.png", "base_T_gripper": {"p": [m], "q": [x, y, z, w]}};
/// blank lines skipped; images unique. "poses.jsonl: line 3: key 'base_T_gripper.q': …".
Expected<std::vector<GripperPose>> parse_gripper_poses(std::string_view jsonl_text,
                                                       std::string_view source);
Expected<std::vector<GripperPose>> load_gripper_poses(const std::filesystem::path& file);

/// The lines parse_gripper_poses reads.
std::string gripper_pose_line(const GripperPose& pose);
/// The document parse_camera_pose reads.
std::string camera_pose_json(const Eigen::Isometry3d& base_T_cam);

}  // namespace lapsurgie::calibration
