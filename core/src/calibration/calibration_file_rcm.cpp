// rcm.json: writer and reader (schema: resources/calibration/README.md).
#include "calibration/file_rules.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::calibration {
namespace {

using file_rules::Json;
using file_rules::kDegreeDecimals;
using file_rules::kMillimetreDecimals;
using file_rules::kPixelDecimals;
using file_rules::OrderedJson;
using file_rules::rounded;
using io::rules::check_object;

// The ports, the board and the camera are all in the robot base frame.
constexpr double kBaseBound = io::rules::kBaseFrameBound;
constexpr const char* kBase = "the robot base";

RcmResult rcm_from_json(const Json& document) {
  file_rules::check_kind_and_version(document, kRcmKind);
  check_object(document, "",
               {"kind", "version", "time_utc", "rcm_mm", "residuals", "base_T_board",
                "base_T_camera", "intrinsics", "board", "inputs"},
               {"note"});
  io::rules::optional_string(document, "", "note");
  RcmResult out;
  out.time = file_rules::time_utc(document);
  const Json& rcm = document.at("rcm_mm");
  check_object(rcm, "rcm_mm", {"left", "right"});
  const Json& residuals = document.at("residuals");
  check_object(residuals, "residuals",
               {"port_spread_mm", "board_rotation_spread_deg", "board_translation_spread_mm",
                "rms_reprojection_px", "frames_used", "frames_rejected", "markers_used"});
  const Json& spread = residuals.at("port_spread_mm");
  check_object(spread, "residuals.port_spread_mm", {"left", "right"});
  for (teleop::Arm arm : teleop::kArms) {
    const std::string name(teleop::to_string(arm));
    out.base_p_rcm[teleop::index_of(arm)] =
        file_rules::point_mm(rcm, "rcm_mm", name.c_str(), kBaseBound, kBase);
    out.port_spread[teleop::index_of(arm)] =
        file_rules::non_negative(spread, "residuals.port_spread_mm", name.c_str(), "mm") / 1000.0;
  }
  out.board_rotation_spread = math::deg_to_rad(
      file_rules::non_negative(residuals, "residuals", "board_rotation_spread_deg", "deg"));
  out.board_translation_spread =
      file_rules::non_negative(residuals, "residuals", "board_translation_spread_mm", "mm") / 1000.0;
  out.rms_reprojection_px = file_rules::non_negative(residuals, "residuals", "rms_reprojection_px", "px");
  out.frames_used = file_rules::integer(residuals, "residuals", "frames_used", 1, 1000000);
  out.frames_rejected = file_rules::integer(residuals, "residuals", "frames_rejected", 0, 1000000);
  out.markers_used = file_rules::integer(residuals, "residuals", "markers_used", 1, 100000);
  out.base_T_board = file_rules::pose_mm(document, "", "base_T_board", kBaseBound, kBase);
  out.base_T_camera = file_rules::pose_mm(document, "", "base_T_camera", kBaseBound, kBase);
  out.intrinsics = file_rules::intrinsics(document, "", "intrinsics");
  out.board = file_rules::text(document, "", "board");
  out.inputs = file_rules::texts(document, "", "inputs");
  return out;
}

}  // namespace

std::string rcm_to_json(const RcmResult& result) {
  OrderedJson out = file_rules::document_header(kRcmKind, result.time);
  OrderedJson rcm;
  OrderedJson spread;
  for (teleop::Arm arm : teleop::kArms) {
    const std::string name(teleop::to_string(arm));
    rcm[name] = file_rules::point_mm_json(result.base_p_rcm[teleop::index_of(arm)]);
    spread[name] = rounded(result.port_spread[teleop::index_of(arm)] * 1000.0, kMillimetreDecimals);
  }
  out["rcm_mm"] = rcm;
  OrderedJson residuals;
  residuals["port_spread_mm"] = spread;
  residuals["board_rotation_spread_deg"] =
      rounded(math::rad_to_deg(result.board_rotation_spread), kDegreeDecimals);
  residuals["board_translation_spread_mm"] =
      rounded(result.board_translation_spread * 1000.0, kMillimetreDecimals);
  residuals["rms_reprojection_px"] = rounded(result.rms_reprojection_px, kPixelDecimals);
  residuals["frames_used"] = result.frames_used;
  residuals["frames_rejected"] = result.frames_rejected;
  residuals["markers_used"] = result.markers_used;
  out["residuals"] = residuals;
  out["base_T_board"] = file_rules::pose_mm_json(result.base_T_board);
  out["base_T_camera"] = file_rules::pose_mm_json(result.base_T_camera);
  out["intrinsics"] = file_rules::intrinsics_json(result.intrinsics);
  out["board"] = result.board;
  out["inputs"] = result.inputs;
  return out.dump(2) + "\n";
}

Expected<RcmResult> parse_rcm_file(std::string_view json_text, std::string_view source) {
  return file_rules::parse_document<RcmResult>(json_text, source, rcm_from_json);
}

}  // namespace lapsurgie::calibration
