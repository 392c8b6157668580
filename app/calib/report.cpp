#include "report.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "lapsurgie/calibration/calibration_files.hpp"

namespace lapsurgie::calib_cli {

using nlohmann::ordered_json;

void print_frame(const std::string& image, const calibration::FrameCheck& check) {
  ordered_json line;
  line["image"] = image;
  line["verdict"] = std::string(calibration::to_string(check.verdict));
  if (!check.reason.empty()) line["reason"] = check.reason;
  line["markers"] = check.detection.markers.size();
  line["corners"] = check.detection.corners.size();
  std::cout << line.dump() << '\n';
}

int finish(std::string_view kind, const calibration::SessionProgress& progress,
           const Expected<std::string>& document, const std::filesystem::path& out) {
  ordered_json summary;
  summary["summary"] = std::string(kind);
  summary["frames_kept"] = progress.frames_kept;
  summary["frames_refused"] = progress.frames_refused;
  summary["frames_needed"] = progress.frames_needed;
  summary["coverage"] = progress.coverage;
  int code = kExitWritten;
  std::string problem;
  if (!document) {
    code = kExitRefused;
    problem = std::string(kind) + " calibration refused: " + document.error().message;
    summary["status"] = "refused";
    summary["reason"] = document.error().message;
  } else if (const auto written = calibration::write_calibration_file(out, *document); !written) {
    code = kExitNotWritten;
    problem = written.error().message;
    summary["status"] = "not_written";
    summary["reason"] = problem;
  } else {
    summary["status"] = "written";
    summary["out"] = written->string();
  }
  if (document) summary["result"] = ordered_json::parse(*document);
  std::cout << summary.dump() << std::endl;
  if (!problem.empty()) std::cerr << "lapsurgie-calib: " << problem << '\n';
  return code;
}

int bad_input(const std::string& message) {
  std::cerr << "lapsurgie-calib: " << message << '\n';
  return kExitBadInput;
}

}  // namespace lapsurgie::calib_cli
