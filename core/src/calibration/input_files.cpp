// The CLI's non-image inputs (input_files.hpp).
#include "lapsurgie/calibration/input_files.hpp"

#include <set>
#include <sstream>

#include "calibration/file_rules.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/io/pose_json.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/sim/stereo_camera.hpp"

namespace lapsurgie::calibration {
namespace {

using file_rules::Json;

template <typename Result, typename Parse>
Expected<Result> load_with(const std::filesystem::path& file, Parse parse) {
  const auto text = io::read_text_file(file);
  if (!text) return text.error();
  return parse(*text, file.string());
}

Eigen::Isometry3d camera_pose_from_json(const Json& document) {
  io::rules::check_object(document, "", {"base_T_cam"}, {"note"});
  io::rules::optional_string(document, "", "note");
  return io::rules::pose(document, "", "base_T_cam");
}

GripperPose gripper_pose_from_json(const Json& line) {
  io::rules::check_object(line, "", {"image", "base_T_gripper"});
  GripperPose out;
  out.image = file_rules::text(line, "", "image");
  if (out.image.find('/') != std::string::npos) {
    io::rules::refuse("image", "must be a file name without a directory (got " +
                                   line.at("image").dump() + ")");
  }
  out.base_T_gripper = io::rules::pose(line, "", "base_T_gripper");
  return out;
}

}  // namespace

CameraIntrinsics left_eye_intrinsics(const sim::StereoCamera& camera) {
  CameraIntrinsics out;
  out.width = camera.eye_width;
  out.height = camera.eye_height;
  out.fx = camera.fx;
  out.fy = camera.fy;
  out.cx = camera.cx;
  out.cy = camera.cy;
  return out;
}

Expected<CameraIntrinsics> parse_camera_intrinsics(std::string_view json_text, std::string_view source) {
  const auto parsed = io::parse_json_document(json_text, source);
  if (!parsed) return parsed.error();
  if (parsed->is_object() && parsed->contains("kind")) {
    auto document = parse_intrinsics_file(json_text, source);
    if (!document) return document.error();
    return document->intrinsics;
  }
  auto stereo = sim::parse_stereo_camera(json_text, source);
  if (!stereo) {
    return Error{stereo.error().message +
                 " (read as a stereo camera file; an intrinsics calibration has \"kind\": \"" +
                 std::string(kIntrinsicsKind) + "\")"};
  }
  return left_eye_intrinsics(stereo.value());
}

Expected<CameraIntrinsics> load_camera_intrinsics(const std::filesystem::path& file) {
  return load_with<CameraIntrinsics>(file, parse_camera_intrinsics);
}

Expected<Eigen::Isometry3d> parse_camera_pose(std::string_view json_text, std::string_view source) {
  return file_rules::parse_document<Eigen::Isometry3d>(json_text, source, camera_pose_from_json);
}

Expected<Eigen::Isometry3d> load_camera_pose(const std::filesystem::path& file) {
  return load_with<Eigen::Isometry3d>(file, parse_camera_pose);
}

Expected<std::vector<GripperPose>> parse_gripper_poses(std::string_view jsonl_text,
                                                       std::string_view source) {
  std::vector<GripperPose> poses;
  std::set<std::string> images;
  std::istringstream lines{std::string(jsonl_text)};
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = std::string(source) + ": line " + std::to_string(number);
    auto pose = file_rules::parse_document<GripperPose>(line, where, gripper_pose_from_json);
    if (!pose) return pose.error();
    if (!images.insert(pose->image).second) {
      return Error{where + ": key 'image': must be unique (got \"" + pose->image +
                   "\" again)"};
    }
    poses.push_back(std::move(pose).value());
  }
  if (poses.empty()) return Error{std::string(source) + ": holds no poses (one JSON object a line)"};
  return poses;
}

Expected<std::vector<GripperPose>> load_gripper_poses(const std::filesystem::path& file) {
  return load_with<std::vector<GripperPose>>(file, parse_gripper_poses);
}

std::string gripper_pose_line(const GripperPose& pose) {
  nlohmann::ordered_json line;
  line["image"] = pose.image;
  line["base_T_gripper"] = io::pose_to_json(pose.base_T_gripper);
  return line.dump();
}

std::string camera_pose_json(const Eigen::Isometry3d& base_T_cam) {
  nlohmann::ordered_json document;
  document["base_T_cam"] = io::pose_to_json(base_T_cam);
  return document.dump(2) + "\n";
}

}  // namespace lapsurgie::calibration
