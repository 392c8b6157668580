// intrinsics-<camera>.json: writer and reader (schema: resources/calibration/README.md).
#include "calibration/file_rules.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"

namespace lapsurgie::calibration {
namespace {

using file_rules::Json;
using file_rules::kPixelDecimals;
using file_rules::kUnitlessDecimals;
using file_rules::OrderedJson;
using file_rules::rounded;
using io::rules::check_object;
using io::rules::refuse;

// The camera's name is part of a file name: keep it to a plain token.
bool is_camera_token(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

IntrinsicsResult intrinsics_from_json(const Json& document) {
  file_rules::check_kind_and_version(document, kIntrinsicsKind);
  check_object(document, "",
               {"kind", "version", "time_utc", "camera", "intrinsics", "residuals", "board", "inputs"},
               {"note"});
  io::rules::optional_string(document, "", "note");
  IntrinsicsResult out;
  out.time = file_rules::time_utc(document);
  out.camera = file_rules::text(document, "", "camera");
  if (!is_camera_token(out.camera)) {
    refuse("camera", "must be 1-64 of a-z, 0-9, '_' or '-' (got " + document.at("camera").dump() +
                         ")");
  }
  out.intrinsics = file_rules::intrinsics(document, "", "intrinsics");
  const Json& residuals = document.at("residuals");
  check_object(residuals, "residuals",
               {"rms_reprojection_px", "max_frame_rms_px", "stddev_px", "coverage", "frames_used",
                "corners_used"});
  out.rms_reprojection_px = file_rules::non_negative(residuals, "residuals", "rms_reprojection_px", "px");
  out.max_frame_rms_px = file_rules::non_negative(residuals, "residuals", "max_frame_rms_px", "px");
  const std::vector<double> stddev = file_rules::numbers(residuals, "residuals", "stddev_px", 4, "px");
  for (std::size_t i = 0; i < 4; ++i) {
    if (!(stddev[i] >= 0.0)) {
      refuse("residuals.stddev_px", "must be 4 numbers ≥ 0 in px (fx, fy, cx, cy) (got " +
                                        residuals.at("stddev_px").dump() + ")");
    }
    out.stddev_px[i] = stddev[i];
  }
  out.coverage = file_rules::non_negative(residuals, "residuals", "coverage", "fraction of the image");
  if (!(out.coverage <= 1.0)) {
    refuse("residuals.coverage", "must be in [0, 1] (got " + io::rules::describe(out.coverage) + ")");
  }
  out.frames_used = file_rules::integer(residuals, "residuals", "frames_used", 1, 1000000);
  out.corners_used = file_rules::integer(residuals, "residuals", "corners_used", 1, 1000000000);
  out.board = file_rules::text(document, "", "board");
  out.inputs = file_rules::texts(document, "", "inputs");
  return out;
}

}  // namespace

std::string intrinsics_to_json(const IntrinsicsResult& result) {
  OrderedJson out = file_rules::document_header(kIntrinsicsKind, result.time);
  out["camera"] = result.camera;
  out["intrinsics"] = file_rules::intrinsics_json(result.intrinsics);
  OrderedJson residuals;
  residuals["rms_reprojection_px"] = rounded(result.rms_reprojection_px, kPixelDecimals);
  residuals["max_frame_rms_px"] = rounded(result.max_frame_rms_px, kPixelDecimals);
  OrderedJson stddev = OrderedJson::array();
  for (double value : result.stddev_px) stddev.push_back(rounded(value, kPixelDecimals));
  residuals["stddev_px"] = stddev;
  residuals["coverage"] = rounded(result.coverage, kUnitlessDecimals);
  residuals["frames_used"] = result.frames_used;
  residuals["corners_used"] = result.corners_used;
  out["residuals"] = residuals;
  out["board"] = result.board;
  out["inputs"] = result.inputs;
  return out.dump(2) + "\n";
}

Expected<IntrinsicsResult> parse_intrinsics_file(std::string_view json_text, std::string_view source) {
  return file_rules::parse_document<IntrinsicsResult>(json_text, source, intrinsics_from_json);
}

}  // namespace lapsurgie::calibration
