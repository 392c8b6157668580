#include "lapsurgie/calibration/calibration_config.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "../io/json_rules.hpp"
#include "lapsurgie/calibration/input_files.hpp"
#include "lapsurgie/sim/stereo_camera.hpp"

namespace lapsurgie::calibration {
namespace {

using nlohmann::json;
using io::rules::array;
using io::rules::check_object;
using io::rules::describe;
using io::rules::element;
using io::rules::got;
using io::rules::integer;
using io::rules::join;
using io::rules::number_in;
using io::rules::refuse;
using io::rules::text;

constexpr double kSecondsPerHour = 3600.0;

// [a, b] of finite numbers, each checked by `rule` (a predicate and its words).
template <typename Check>
std::array<double, 2> pair_of(const json& object, const std::string& path, const char* key,
                              const char* rule, Check check) {
  const json& value = array(object, path, key);
  if (value.size() != 2) refuse(join(path, key), std::string("must be [a, b]: ") + rule);
  std::array<double, 2> out{};
  for (std::size_t i = 0; i < 2; ++i) {
    const json& item = value.at(i);
    if (!item.is_number() || !std::isfinite(item.get<double>()) || !check(item.get<double>())) {
      refuse(element(join(path, key), i), std::string(rule) + " (got " + got(item) + ")");
    }
    out[i] = item.get<double>();
  }
  return out;
}

CameraIntrinsics read_intrinsics(const json& object, const std::string& path) {
  check_object(object, path, {"size_px", "focal_length_px", "principal_point_px", "distortion"});
  CameraIntrinsics out;
  const auto size = pair_of(object, path, "size_px", "must be an integer in [16, 8192] px",
                            [](double v) { return v == std::floor(v) && v >= 16 && v <= 8192; });
  out.width = static_cast<int>(size[0]);
  out.height = static_cast<int>(size[1]);
  const auto focal = pair_of(object, path, "focal_length_px", "must be a number > 0 px",
                             [](double v) { return v > 0.0; });
  out.fx = focal[0];
  out.fy = focal[1];
  const auto centre = pair_of(object, path, "principal_point_px", "must be a number in px",
                              [](double) { return true; });
  out.cx = centre[0];
  out.cy = centre[1];
  if (out.cx < 0.0 || out.cx > out.width || out.cy < 0.0 || out.cy > out.height) {
    refuse(join(path, "principal_point_px"),
           "must lie inside the image (got [" + describe(out.cx) + ", " + describe(out.cy) + "])");
  }
  const json& distortion = array(object, path, "distortion");
  if (distortion.size() != 5) {
    refuse(join(path, "distortion"), "must be [k1, k2, p1, p2, k3] (got " +
                                         std::to_string(distortion.size()) + " numbers)");
  }
  for (std::size_t i = 0; i < 5; ++i) {
    const json& item = distortion.at(i);
    if (!item.is_number() || !std::isfinite(item.get<double>()) || std::abs(item.get<double>()) > 10.0) {
      refuse(element(join(path, "distortion"), i),
             "must be a finite number in [-10, 10] (got " + got(item) + ")");
    }
    out.distortion[i] = item.get<double>();
  }
  return out;
}

template <typename Spec, typename Loader, typename Shipped>
Spec read_board(const json& object, const std::string& path, const char* key,
                const std::filesystem::path& base_dir, Loader load, Shipped shipped) {
  const std::string name = text(object, path, key, false, "a board file or \"shipped\"");
  if (name == "shipped") return shipped();
  const std::filesystem::path file = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name)
                                                                               : base_dir / name;
  auto loaded = load(file);
  if (!loaded) refuse(join(path, key), "cannot be used: " + loaded.error().message);
  return loaded.value();
}

}  // namespace

CalibrationConfig read_calibration_config(const json& object, const std::string& path,
                                          const std::filesystem::path& base_dir) {
  check_object(object, path,
               {"directory", "max_age_h", "trainer_board", "charuco_target", "calibration_camera",
                "endoscope_intrinsics"});
  CalibrationConfig out;
  out.present = true;
  const std::string directory =
      text(object, path, "directory", true, "the calibration directory (\"\": the user's)");
  if (!directory.empty()) {
    out.directory = std::filesystem::path(directory).is_absolute() ? std::filesystem::path(directory)
                                                                   : base_dir / directory;
  }
  out.max_age = number_in(object, path, "max_age_h", 0.0, 8760.0, true, "h") * kSecondsPerHour;
  out.trainer_board = read_board<TrainerBoardSpec>(object, path, "trainer_board", base_dir,
                                                   load_trainer_board, shipped_trainer_board);
  out.charuco_target = read_board<CharucoBoardSpec>(object, path, "charuco_target", base_dir,
                                                    load_charuco_board, shipped_charuco_board);
  const std::string camera_path = join(path, "calibration_camera");
  const json& camera = object.at("calibration_camera");
  check_object(camera, camera_path, {"base_T_cam", "video_port", "intrinsics"});
  out.base_T_calibration_camera =
      io::rules::bounded_pose(camera, camera_path, "base_T_cam", io::rules::kBaseFrameBound, "the robot base");
  out.calibration_camera_port = integer(camera, camera_path, "video_port", 1, 65535);
  out.calibration_camera_intrinsics =
      read_intrinsics(camera.at("intrinsics"), join(camera_path, "intrinsics"));
  out.endoscope_intrinsics =
      read_intrinsics(object.at("endoscope_intrinsics"), join(path, "endoscope_intrinsics"));
  return out;
}

CalibrationConfig default_calibration_config() {
  CalibrationConfig out;
  out.trainer_board = shipped_trainer_board();
  out.charuco_target = shipped_charuco_board();
  out.calibration_camera_intrinsics = left_eye_intrinsics(sim::kDefaultStereoCamera);
  out.endoscope_intrinsics = left_eye_intrinsics(sim::kDefaultStereoCamera);
  return out;
}

teleop::RcmCalibration rcm_calibration_for(const CalibrationSet& set, teleop::Arm arm) {
  teleop::RcmCalibration out;
  if (!set.rcm_status.valid || !set.rcm) {
    out.reason = "no valid RCM calibration: " +
                 (set.rcm_status.reason.empty() ? std::string("none loaded") : set.rcm_status.reason);
    return out;
  }
  const Eigen::Vector3d& port = set.rcm->base_p_rcm[teleop::index_of(arm)];
  if (!port.allFinite()) {
    out.reason = "no valid RCM calibration: " + set.rcm_status.source + " has no finite port for " +
                 std::string(teleop::to_string(arm));
    return out;
  }
  out.valid = true;
  out.base_p_rcm = port;
  return out;
}

}  // namespace lapsurgie::calibration
