#pragma once
// The rules of the calibration files in human units (mm, deg, px), on top of
// the console configuration's (io/json_rules.hpp): each reader throws
// io::rules::Refusal naming the dotted key and the rule; each writer rounds
// to the precision it prints so that a file read back says the same.

#include <Eigen/Geometry>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "io/json_rules.hpp"
#include "lapsurgie/calibration/image.hpp"
#include "lapsurgie/calibration/results.hpp"
#include "lapsurgie/io/json_document.hpp"

namespace lapsurgie::calibration::file_rules {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

// Printed precision: 1 nm, 1 µdeg, 1 µpx; quaternions and distortion 1e-12.
inline constexpr int kMillimetreDecimals = 6;
inline constexpr int kDegreeDecimals = 6;
inline constexpr int kPixelDecimals = 6;
inline constexpr int kUnitlessDecimals = 12;

/// `value` rounded to `decimals` decimals (what the file says).
double rounded(double value, int decimals);

/// An integer (a JSON number without fraction) in [min, max].
int integer(const Json& object, const std::string& path, const char* key, int min, int max);
/// A finite number, in `unit`.
double finite_number(const Json& object, const std::string& path, const char* key,
                     const char* unit);
/// A finite number ≥ 0, in `unit`.
double non_negative(const Json& object, const std::string& path, const char* key,
                    const char* unit);
/// A non-empty string.
std::string text(const Json& object, const std::string& path, const char* key);
/// An array of strings (any length).
std::vector<std::string> texts(const Json& object, const std::string& path, const char* key);
/// An array of `count` finite numbers in `unit`.
std::vector<double> numbers(const Json& object, const std::string& path, const char* key,
                            std::size_t count, const char* unit);

/// "kind" equal to `kind` and "version" equal to kCalibrationFileVersion,
/// checked before anything else (a newer version may have other keys).
void check_kind_and_version(const Json& document, std::string_view kind);
/// "time_utc" through parse_utc.
UnixMillis time_utc(const Json& document);

// m, per coordinate, for positions in each frame (io::rules::kBaseFrameBound
// for the robot base): a trainer board is under 0.5 m across, a target on
// the gripper within a hand's width of it.
inline constexpr double kBoardFrameBound = 1.0;
inline constexpr double kGripperFrameBound = 0.5;

/// {"p_mm": [x, y, z], "q": [x, y, z, w]} → a pose in m, p within ±`bound`
/// m of the origin of `frame` (named in the refusal).
Eigen::Isometry3d pose_mm(const Json& object, const std::string& path, const char* key, double bound,
                          const char* frame);
OrderedJson pose_mm_json(const Eigen::Isometry3d& a_T_b);

/// [x, y, z] in mm → m, within ±`bound` m of the origin of `frame`.
Eigen::Vector3d point_mm(const Json& object, const std::string& path, const char* key, double bound,
                         const char* frame);
OrderedJson point_mm_json(const Eigen::Vector3d& point);

/// {"image_size_px", "focal_length_px", "principal_point_px", "distortion"}.
CameraIntrinsics intrinsics(const Json& object, const std::string& path, const char* key);
OrderedJson intrinsics_json(const CameraIntrinsics& intrinsics);

/// The common start of every document.
OrderedJson document_header(std::string_view kind, UnixMillis time);

/// Runs `read` on the parsed text; a refusal becomes "<source>: <message>".
template <typename Result, typename Read>
Expected<Result> parse_document(std::string_view json_text, std::string_view source, Read read) {
  const auto parsed = io::parse_json_document(json_text, source);
  if (!parsed) return parsed.error();
  try {
    return Expected<Result>(read(parsed.value()));
  } catch (const std::exception& error) {
    return Error{std::string(source) + ": " + error.what()};
  }
}

}  // namespace lapsurgie::calibration::file_rules
