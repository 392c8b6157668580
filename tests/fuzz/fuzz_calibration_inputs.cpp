// lapsurgie-calib's input files (core calibration input_files): byte 0
// picks the kind, 0 camera intrinsics (a calibration document or a
// simulator camera file), 1 the calibration camera's pose, 2 the
// registration's gripper poses (JSON lines); the rest is the file.
#include "fuzz_common.hpp"
#include "lapsurgie/calibration/input_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace calibration = lapsurgie::calibration;
  using lapsurgie::fuzz::check;
  lapsurgie::fuzz::Dispatch in;
  if (!lapsurgie::fuzz::split_kind(data, size, 3, in)) return 0;
  const auto text = lapsurgie::fuzz::as_text(in.data, in.size);
  switch (in.kind) {
    case 0:
      (void)calibration::parse_camera_intrinsics(text, "fuzz-intrinsics.json");
      break;
    case 1:
      if (auto pose = calibration::parse_camera_pose(text, "fuzz-pose.json")) {
        check(static_cast<bool>(calibration::parse_camera_pose(calibration::camera_pose_json(*pose), "rt")),
              "an accepted camera pose does not read back");
      }
      break;
    default:
      if (auto poses = calibration::parse_gripper_poses(text, "fuzz-poses.jsonl")) {
        std::string lines;
        for (const auto& pose : *poses) lines += calibration::gripper_pose_line(pose) + "\n";
        auto again = calibration::parse_gripper_poses(lines, "rt");
        check(again && again->size() == poses->size(), "accepted gripper poses do not read back");
      }
      break;
  }
  return 0;
}
