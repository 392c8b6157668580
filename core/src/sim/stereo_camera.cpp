#include "lapsurgie/sim/stereo_camera.hpp"

#include <cmath>
#include <exception>

#include "../io/json_rules.hpp"
#include "stereo_camera_json.hpp"
#include "lapsurgie/io/json_document.hpp"
#include "lapsurgie/io/text_file.hpp"

namespace lapsurgie::sim {
namespace {

using io::rules::describe;
using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr int kMinEyeSide = 64;
constexpr int kMaxEyeSide = 4096;
constexpr double kMaxFps = 240.0;
constexpr double kMaxBaseline = 0.100;  // m
constexpr double kMinFov = 1.0 * kPi / 180.0;
constexpr double kMaxFov = 170.0 * kPi / 180.0;

using io::rules::join;

std::string violation(const std::string& key, const std::string& rule, const std::string& got) {
  return "key '" + key + "': " + rule + " (got " + got + ")";
}

std::string side_violation(const std::string& key, int side, int max) {
  if (side >= kMinEyeSide && side <= max && side % 2 == 0) return {};
  return violation(key,
                   "must be even integers, width and height in [" + std::to_string(kMinEyeSide) +
                       ", " + std::to_string(max) + "] px",
                   std::to_string(side));
}

// Two numbers; integers when asked (a JSON 1280.0 is an integer, 1280.5 is not).
Eigen::Vector2d pair(const json& document, const std::string& path, const char* key,
                     const std::string& rule, bool integers) {
  const json& value = document.at(key);
  if (!value.is_array() || value.size() != 2) {
    io::rules::refuse(join(path, key), rule + " (got " + value.dump() + ")");
  }
  Eigen::Vector2d out;
  for (int i = 0; i < 2; ++i) {
    const json& item = value[static_cast<std::size_t>(i)];
    const bool ok = item.is_number() && std::isfinite(item.get<double>()) &&
                    (!integers || std::floor(item.get<double>()) == item.get<double>());
    if (!ok) io::rules::refuse(join(path, key), rule + " (got " + value.dump() + ")");
    out[i] = item.get<double>();
  }
  return out;
}

double number(const json& document, const std::string& path, const char* key, const char* unit) {
  const json& value = document.at(key);
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    io::rules::refuse(join(path, key), std::string("must be a number in ") + unit + " (got " +
                                           value.dump() + ")");
  }
  return value.get<double>();
}

}  // namespace

StereoCamera stereo_camera_from_json(const json& document, const std::string& path) {
  io::rules::check_object(
      document, path,
      {"eye_size_px", "fps", "focal_length_px", "principal_point_px", "baseline_mm"}, {"note"});
  io::rules::optional_string(document, path, "note");
  StereoCamera camera;
  const Eigen::Vector2d size =
      pair(document, path, "eye_size_px", "must be [width, height], two integers in px", true);
  // Range-checked here already: casting an out-of-range double to int is undefined.
  for (int i = 0; i < 2; ++i) {
    if (!(size[i] >= kMinEyeSide && size[i] <= kMaxEyeSide)) {
      io::rules::refuse(join(path, "eye_size_px"), "must be even integers, width and height in [" +
                                           std::to_string(kMinEyeSide) + ", " +
                                           std::to_string(kMaxEyeSide) + "] px (got " +
                                           describe(size[i]) + ")");
    }
  }
  camera.eye_width = static_cast<int>(size[0]);
  camera.eye_height = static_cast<int>(size[1]);
  camera.fps = number(document, path, "fps", "Hz");
  const Eigen::Vector2d focal =
      pair(document, path, "focal_length_px", "must be [fx, fy], two numbers in px", false);
  camera.fx = focal[0];
  camera.fy = focal[1];
  const Eigen::Vector2d centre =
      pair(document, path, "principal_point_px", "must be [cx, cy], two numbers in px", false);
  camera.cx = centre[0];
  camera.cy = centre[1];
  camera.baseline = number(document, path, "baseline_mm", "mm") * 1e-3;
  if (auto why = find_stereo_camera_violation(camera, path); !why.empty()) {
    throw io::rules::Refusal(why);
  }
  return camera;
}

Eigen::Isometry3d StereoCamera::cam_T_eye(Eye eye) const {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  if (eye == Eye::right) out.translation().x() = baseline;
  return out;
}

Eigen::Vector3d StereoCamera::eye_point(Eye eye, const Eigen::Vector3d& cam_p) const {
  return eye == Eye::right ? Eigen::Vector3d(cam_p.x() - baseline, cam_p.y(), cam_p.z()) : cam_p;
}

Eigen::Vector2d StereoCamera::project(const Eigen::Vector3d& eye_p) const {
  return {fx * eye_p.x() / eye_p.z() + cx, fy * eye_p.y() / eye_p.z() + cy};
}

Eigen::Vector2d StereoCamera::project(Eye eye, const Eigen::Vector3d& cam_p) const {
  return project(eye_point(eye, cam_p));
}

double StereoCamera::horizontal_fov() const {
  return std::atan(cx / fx) + std::atan((eye_width - 1 - cx) / fx);
}

std::string find_stereo_camera_violation(const StereoCamera& camera) {
  return find_stereo_camera_violation(camera, "");
}

std::string find_stereo_camera_violation(const StereoCamera& camera, const std::string& path) {
  const std::string eye_size = join(path, "eye_size_px");
  const std::string focal = join(path, "focal_length_px");
  if (auto v = side_violation(eye_size, camera.eye_width, kMaxEyeSide); !v.empty()) return v;
  if (auto v = side_violation(eye_size, camera.eye_height, kMaxEyeSide); !v.empty()) return v;
  if (!(camera.fps > 0.0 && camera.fps <= kMaxFps)) {
    return violation(join(path, "fps"), "must be a number in (0, " + describe(kMaxFps) + "] Hz",
                     describe(camera.fps));
  }
  if (!(std::isfinite(camera.fx) && camera.fx > 0.0 && std::isfinite(camera.fy) &&
        camera.fy > 0.0)) {
    return violation(focal, "must be two positive numbers in px",
                     "[" + describe(camera.fx) + ", " + describe(camera.fy) + "]");
  }
  if (!(camera.cx >= 0.0 && camera.cx <= camera.eye_width - 1 && camera.cy >= 0.0 &&
        camera.cy <= camera.eye_height - 1)) {
    return violation(join(path, "principal_point_px"),
                     "must lie inside the eye image, [0, " + std::to_string(camera.eye_width - 1) +
                         "] × [0, " + std::to_string(camera.eye_height - 1) + "] px",
                     "[" + describe(camera.cx) + ", " + describe(camera.cy) + "]");
  }
  const double fov = camera.horizontal_fov();
  if (!(fov >= kMinFov && fov <= kMaxFov)) {
    return violation(focal,
                     "must give a horizontal field of view in [1, 170] deg with this eye width",
                     describe(fov * 180.0 / kPi) + " deg");
  }
  if (!(camera.baseline > 0.0 && camera.baseline <= kMaxBaseline)) {
    return violation(join(path, "baseline_mm"), "must be a number in (0, " + describe(kMaxBaseline * 1e3) +
                                        "] mm",
                     describe(camera.baseline * 1e3));
  }
  return {};
}

Expected<StereoCamera> parse_stereo_camera(std::string_view json_text, std::string_view source) {
  const auto parsed = io::parse_json_document(json_text, source);
  if (!parsed) return parsed.error();
  try {
    return stereo_camera_from_json(parsed.value(), "");
  } catch (const std::exception& error) {
    return Error{std::string(source) + ": " + error.what()};
  }
}

Expected<StereoCamera> load_stereo_camera(const std::filesystem::path& file) {
  const auto text = io::read_text_file(file);
  if (!text) return text.error();
  return parse_stereo_camera(*text, file.string());
}


std::string stereo_camera_to_json(const StereoCamera& camera, const std::string& note) {
  nlohmann::ordered_json document;
  if (!note.empty()) document["note"] = note;
  document["eye_size_px"] = {camera.eye_width, camera.eye_height};
  document["fps"] = camera.fps;
  document["focal_length_px"] = {camera.fx, camera.fy};
  document["principal_point_px"] = {camera.cx, camera.cy};
  document["baseline_mm"] = camera.baseline * 1e3;
  return document.dump(2) + "\n";
}

}  // namespace lapsurgie::sim
