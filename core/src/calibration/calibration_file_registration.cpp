// registration.json: writer and reader (schema: resources/calibration/README.md).
#include "calibration/file_rules.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::calibration {
namespace {

using file_rules::Json;
using file_rules::kDegreeDecimals;
using file_rules::kMillimetreDecimals;
using file_rules::kPixelDecimals;
using file_rules::OrderedJson;
using file_rules::rounded;
using io::rules::check_object;

// cv::calibrateHandEye's methods, by the names the files use.
constexpr const char* kMethods[] = {"tsai", "park", "horaud", "andreff", "daniilidis"};

RegistrationResult registration_from_json(const Json& document) {
  file_rules::check_kind_and_version(document, kRegistrationKind);
  check_object(document, "",
               {"kind", "version", "time_utc", "base_T_cam", "gripper_T_target", "residuals",
                "method", "intrinsics", "board", "inputs"},
               {"note"});
  io::rules::optional_string(document, "", "note");
  RegistrationResult out;
  out.time = file_rules::time_utc(document);
  out.base_T_cam = file_rules::pose_mm(document, "", "base_T_cam", io::rules::kBaseFrameBound,
                                     "the robot base");
  out.gripper_T_target = file_rules::pose_mm(document, "", "gripper_T_target",
                                           file_rules::kGripperFrameBound, "the gripper");
  const Json& residuals = document.at("residuals");
  check_object(residuals, "residuals",
               {"rotation_spread_deg", "translation_spread_mm", "rms_reprojection_px",
                "rotation_range_deg", "poses_used", "poses_rejected"});
  out.rotation_spread =
      math::deg_to_rad(file_rules::non_negative(residuals, "residuals", "rotation_spread_deg", "deg"));
  out.translation_spread =
      file_rules::non_negative(residuals, "residuals", "translation_spread_mm", "mm") / 1000.0;
  out.rms_reprojection_px = file_rules::non_negative(residuals, "residuals", "rms_reprojection_px", "px");
  const double range_deg = file_rules::non_negative(residuals, "residuals", "rotation_range_deg", "deg");
  if (!(range_deg <= 180.0)) {
    io::rules::refuse("residuals.rotation_range_deg",
                      "must be in [0, 180] deg (got " + io::rules::describe(range_deg) + ")");
  }
  out.rotation_range = math::deg_to_rad(range_deg);
  out.poses_used = file_rules::integer(residuals, "residuals", "poses_used", 3, 1000000);
  out.poses_rejected = file_rules::integer(residuals, "residuals", "poses_rejected", 0, 1000000);
  out.method = file_rules::text(document, "", "method");
  bool known = false;
  for (const char* method : kMethods) known = known || out.method == method;
  if (!known) {
    io::rules::refuse("method", "must be one of tsai, park, horaud, andreff, daniilidis (got " +
                                    document.at("method").dump() + ")");
  }
  out.intrinsics = file_rules::intrinsics(document, "", "intrinsics");
  out.board = file_rules::text(document, "", "board");
  out.inputs = file_rules::texts(document, "", "inputs");
  return out;
}

}  // namespace

std::string registration_to_json(const RegistrationResult& result) {
  OrderedJson out = file_rules::document_header(kRegistrationKind, result.time);
  out["base_T_cam"] = file_rules::pose_mm_json(result.base_T_cam);
  out["gripper_T_target"] = file_rules::pose_mm_json(result.gripper_T_target);
  OrderedJson residuals;
  residuals["rotation_spread_deg"] = rounded(math::rad_to_deg(result.rotation_spread), kDegreeDecimals);
  residuals["translation_spread_mm"] = rounded(result.translation_spread * 1000.0, kMillimetreDecimals);
  residuals["rms_reprojection_px"] = rounded(result.rms_reprojection_px, kPixelDecimals);
  residuals["rotation_range_deg"] = rounded(math::rad_to_deg(result.rotation_range), kDegreeDecimals);
  residuals["poses_used"] = result.poses_used;
  residuals["poses_rejected"] = result.poses_rejected;
  out["residuals"] = residuals;
  out["method"] = result.method;
  out["intrinsics"] = file_rules::intrinsics_json(result.intrinsics);
  out["board"] = result.board;
  out["inputs"] = result.inputs;
  return out.dump(2) + "\n";
}

Expected<RegistrationResult> parse_registration_file(std::string_view json_text,
                                                     std::string_view source) {
  return file_rules::parse_document<RegistrationResult>(json_text, source, registration_from_json);
}

}  // namespace lapsurgie::calibration
