#pragma once
// Calibration files: one versioned JSON document per kind, written by the
// wizards and lapsurgie-calib, read by the console (schema:
// resources/calibration/README.md). Human units in the file (mm, deg, px),
// SI in the results. Every document starts
//   {"kind": "lapsurgie.calibration.<intrinsics|rcm|registration>", "version": 1,
//    "time_utc": "2026-12-15T03:04:05.678Z", …}
// and carries its residuals and inputs. Unknown keys are refused; a refusal
// names the file, the dotted key and the rule. Writing is atomic (a
// temporary file renamed over the old one).
//
// The console's calibration directory holds, by these names:
//   intrinsics-<camera>.json   (camera: "endoscope", "calibration_camera")
//   rcm.json
//   registration.json

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "lapsurgie/calibration/results.hpp"
#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/teleop/rcm_calibration.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::calibration {

inline constexpr int kCalibrationFileVersion = 1;
inline constexpr std::string_view kIntrinsicsKind = "lapsurgie.calibration.intrinsics";
inline constexpr std::string_view kRcmKind = "lapsurgie.calibration.rcm";
inline constexpr std::string_view kRegistrationKind = "lapsurgie.calibration.registration";

std::string intrinsics_to_json(const IntrinsicsResult& result);
std::string rcm_to_json(const RcmResult& result);
std::string registration_to_json(const RegistrationResult& result);

Expected<IntrinsicsResult> parse_intrinsics_file(std::string_view json_text, std::string_view source);
Expected<RcmResult> parse_rcm_file(std::string_view json_text, std::string_view source);
Expected<RegistrationResult> parse_registration_file(std::string_view json_text,
                                                     std::string_view source);

/// Atomic write (temporary file in the same directory, then rename); the
/// directory is created when missing. Error names the file and the reason.
Expected<std::filesystem::path> write_calibration_file(const std::filesystem::path& file,
                                                       const std::string& json_text);

std::filesystem::path intrinsics_file(const std::filesystem::path& directory, std::string_view camera);
std::filesystem::path rcm_file(const std::filesystem::path& directory);
std::filesystem::path registration_file(const std::filesystem::path& directory);

/// Whether a calibration may be used now, and if not why (for the
/// supervisor's "why not engaging" and the GUI).
struct CalibrationStatus {
  bool valid = false;
  std::string reason;   ///< why not ("no RCM calibration in /x/calibration (rcm.json missing)")
  std::string source;   ///< the file, when one was read
  UnixMillis time = 0;  ///< when it was made, when known
  /// Not valid only because it is older than the maximum age (read, within
  /// its rules, not from the future): a procedure under way keeps it, the
  /// next engage is refused.
  bool expired = false;
};

/// What the console uses from a calibration directory.
struct CalibrationSet {
  std::optional<RcmResult> rcm;                     ///< when rcm.json is valid and fresh
  CalibrationStatus rcm_status;
  std::optional<RegistrationResult> registration;   ///< when registration.json is valid and fresh
  CalibrationStatus registration_status;            ///< valid=false + reason "none" when absent
  bool registration_present = false;                ///< a registration file exists (valid or not)
  /// The results of files that are not valid only by age (status.expired).
  std::optional<RcmResult> expired_rcm;
  std::optional<RegistrationResult> expired_registration;
};

/// Reads the directory's rcm.json and registration.json and judges them:
/// missing, refused by the parser (the parser's message), made in the
/// future or more than `max_age_s` before `now`, residuals over the rules
/// they were solved with (port spread > 1 mm, registration spreads
/// > 0.5°/2 mm) → not valid, with the reason.
CalibrationSet load_calibration_set(const std::filesystem::path& directory, UnixMillis now,
                                    double max_age_s);

/// The loop's view of an arm whose rcm.json is not valid only by age:
/// {valid false, the file's port, the reason, expired true}; nullopt when
/// the RCM file is valid, missing, refused, or has no finite port for the arm.
std::optional<teleop::RcmCalibration> expired_rcm_calibration(const CalibrationSet& set, teleop::Arm arm);

/// The wall clock as UnixMillis.
UnixMillis unix_millis_now();

}  // namespace lapsurgie::calibration
