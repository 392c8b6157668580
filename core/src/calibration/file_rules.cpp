#include "calibration/file_rules.hpp"

#include <cmath>
#include <limits>

#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::calibration::file_rules {
namespace {

using io::rules::describe;
using io::rules::join;
using io::rules::refuse;

std::string got(const Json& value) {
  if (value.is_number()) return describe(value.get<double>());
  return value.dump();
}

std::string in_quotes(std::string_view text) {
  std::string out(1, '"');
  out.append(text);
  out.push_back('"');
  return out;
}

}  // namespace

double rounded(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double out = std::round(value * scale) / scale;
  return out == 0.0 ? 0.0 : out;  // no "-0.0" in the file
}

int integer(const Json& object, const std::string& path, const char* key, int min, int max) {
  const Json& value = object.at(key);
  const std::string rule = max == std::numeric_limits<int>::max()
                               ? "must be an integer ≥ " + std::to_string(min)
                               : "must be an integer in [" + std::to_string(min) + ", " +
                                     std::to_string(max) + "]";
  const bool whole = value.is_number() && std::isfinite(value.get<double>()) &&
                     std::floor(value.get<double>()) == value.get<double>();
  // Range-checked as a double: casting an out-of-range double to int is undefined.
  if (!whole || value.get<double>() < min || value.get<double>() > max) {
    refuse(join(path, key), rule + " (got " + got(value) + ")");
  }
  return static_cast<int>(value.get<double>());
}

double finite_number(const Json& object, const std::string& path, const char* key,
                     const char* unit) {
  const Json& value = object.at(key);
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    refuse(join(path, key), std::string("must be a finite number in ") + unit + " (got " +
                                got(value) + ")");
  }
  return value.get<double>();
}

double non_negative(const Json& object, const std::string& path, const char* key,
                    const char* unit) {
  const Json& value = object.at(key);
  if (!value.is_number() || !(std::isfinite(value.get<double>()) && value.get<double>() >= 0.0)) {
    refuse(join(path, key), std::string("must be a number ≥ 0 in ") + unit + " (got " +
                                got(value) + ")");
  }
  return value.get<double>();
}

std::string text(const Json& object, const std::string& path, const char* key) {
  const Json& value = object.at(key);
  if (!value.is_string() || value.get<std::string>().empty()) {
    refuse(join(path, key), "must be a non-empty string (got " + value.dump() + ")");
  }
  return value.get<std::string>();
}

std::vector<std::string> texts(const Json& object, const std::string& path, const char* key) {
  const Json& items = io::rules::array(object, path, key);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!items[i].is_string()) {
      refuse(io::rules::element(join(path, key), i),
             "must be a string (got " + items[i].dump() + ")");
    }
    out.push_back(items[i].get<std::string>());
  }
  return out;
}

std::vector<double> numbers(const Json& object, const std::string& path, const char* key,
                            std::size_t count, const char* unit) {
  const Json& value = object.at(key);
  const std::string rule =
      "must be an array of " + std::to_string(count) + " finite numbers in " + unit;
  if (!value.is_array() || value.size() != count) refuse(join(path, key), rule + " (got " + value.dump() + ")");
  std::vector<double> out;
  for (const Json& item : value) {
    if (!item.is_number() || !std::isfinite(item.get<double>())) {
      refuse(join(path, key), rule + " (got " + value.dump() + ")");
    }
    out.push_back(item.get<double>());
  }
  return out;
}

void check_kind_and_version(const Json& document, std::string_view kind) {
  if (!document.is_object()) throw io::rules::Refusal("the document must be a JSON object");
  if (!document.contains("kind")) refuse("kind", "missing (must be " + in_quotes(kind) + ")");
  const Json& value = document.at("kind");
  if (!value.is_string() || value.get<std::string>() != kind) {
    refuse("kind", "must be " + in_quotes(kind) + " (got " + value.dump() + ")");
  }
  if (!document.contains("version")) {
    refuse("version", "missing (must be " + std::to_string(kCalibrationFileVersion) + ")");
  }
  const Json& version = document.at("version");
  if (!version.is_number() || version.get<double>() != kCalibrationFileVersion) {
    refuse("version",
           "must be " + std::to_string(kCalibrationFileVersion) + " (got " + got(version) + ")");
  }
}

UnixMillis time_utc(const Json& document) {
  const std::string value = text(document, "", "time_utc");
  const auto time = parse_utc(value);
  if (!time) {
    refuse("time_utc", "must be ISO 8601 UTC like \"2026-12-15T03:04:05.678Z\" (got " +
                           in_quotes(value) + ")");
  }
  return *time;
}

Eigen::Vector3d point_mm(const Json& object, const std::string& path, const char* key, double bound,
                         const char* frame) {
  const std::vector<double> mm = numbers(object, path, key, 3, "mm");
  const Eigen::Vector3d p = Eigen::Vector3d(mm[0], mm[1], mm[2]) / 1000.0;
  io::rules::check_bounded(p, join(path, key), bound, frame, "mm", 1000.0);
  return p;
}

OrderedJson point_mm_json(const Eigen::Vector3d& point) {
  OrderedJson out = OrderedJson::array();
  for (int i = 0; i < 3; ++i) out.push_back(rounded(point[i] * 1000.0, kMillimetreDecimals));
  return out;
}

Eigen::Isometry3d pose_mm(const Json& object, const std::string& path, const char* key, double bound,
                          const char* frame) {
  const std::string here = join(path, key);
  io::rules::check_object(object.at(key), here, {"p_mm", "q"});
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = point_mm(object.at(key), here, "p_mm", bound, frame);
  out.linear() = io::rules::quaternion(object.at(key), here, "q").toRotationMatrix();
  return out;
}

OrderedJson pose_mm_json(const Eigen::Isometry3d& a_T_b) {
  const Eigen::Quaterniond q = math::canonical_quaternion(a_T_b.linear());
  OrderedJson out;
  out["p_mm"] = point_mm_json(a_T_b.translation());
  out["q"] = {rounded(q.x(), kUnitlessDecimals), rounded(q.y(), kUnitlessDecimals),
              rounded(q.z(), kUnitlessDecimals), rounded(q.w(), kUnitlessDecimals)};
  return out;
}

CameraIntrinsics intrinsics(const Json& object, const std::string& path, const char* key) {
  const std::string here = join(path, key);
  const Json& value = object.at(key);
  io::rules::check_object(value, here,
                          {"image_size_px", "focal_length_px", "principal_point_px", "distortion"});
  CameraIntrinsics out;
  const Json& size = value.at("image_size_px");
  const std::string size_key = join(here, "image_size_px");
  if (!size.is_array() || size.size() != 2) {
    refuse(size_key, "must be [width, height], two integers in [1, 65536] px (got " + size.dump() + ")");
  }
  const Json size_object = {{"width", size[0]}, {"height", size[1]}};
  out.width = integer(size_object, size_key, "width", 1, 65536);
  out.height = integer(size_object, size_key, "height", 1, 65536);
  const std::vector<double> focal = numbers(value, here, "focal_length_px", 2, "px");
  const std::vector<double> centre = numbers(value, here, "principal_point_px", 2, "px");
  out.fx = focal[0];
  out.fy = focal[1];
  out.cx = centre[0];
  out.cy = centre[1];
  if (!(out.fx > 0.0 && out.fy > 0.0)) {
    refuse(join(here, "focal_length_px"),
           "must be two positive numbers in px (got " + value.at("focal_length_px").dump() + ")");
  }
  if (!(out.cx >= -0.5 && out.cx <= out.width - 0.5 && out.cy >= -0.5 &&
        out.cy <= out.height - 0.5)) {
    refuse(join(here, "principal_point_px"),
           "must lie inside the image (got " + value.at("principal_point_px").dump() + ")");
  }
  const std::vector<double> k = numbers(value, here, "distortion", 5, "OpenCV's order k1 k2 p1 p2 k3");
  for (std::size_t i = 0; i < 5; ++i) out.distortion[i] = k[i];
  return out;
}

OrderedJson intrinsics_json(const CameraIntrinsics& intrinsics) {
  OrderedJson out;
  out["image_size_px"] = {intrinsics.width, intrinsics.height};
  out["focal_length_px"] = {rounded(intrinsics.fx, kPixelDecimals),
                            rounded(intrinsics.fy, kPixelDecimals)};
  out["principal_point_px"] = {rounded(intrinsics.cx, kPixelDecimals),
                               rounded(intrinsics.cy, kPixelDecimals)};
  OrderedJson k = OrderedJson::array();
  for (double coefficient : intrinsics.distortion) k.push_back(rounded(coefficient, kUnitlessDecimals));
  out["distortion"] = k;
  return out;
}

OrderedJson document_header(std::string_view kind, UnixMillis time) {
  OrderedJson out;
  out["kind"] = std::string(kind);
  out["version"] = kCalibrationFileVersion;
  out["time_utc"] = format_utc(time);
  return out;
}

}  // namespace lapsurgie::calibration::file_rules
