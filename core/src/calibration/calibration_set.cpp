// Judging a calibration directory for the console (load_calibration_set).
#include <cmath>
#include <cstdio>
#include <system_error>

#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::calibration {
namespace {

// The rules a file must still meet when it is used (calibration_files.hpp).
constexpr double kMaxPortSpread = 0.001;                         // m
constexpr double kMaxRegistrationRotationSpread = 0.5 * M_PI / 180.0;  // rad
constexpr double kMaxRegistrationTranslationSpread = 0.002;      // m

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string describe_duration(double seconds) {
  if (seconds < 120.0) return fixed(seconds, 0) + " s";
  if (seconds < 7200.0) return fixed(seconds / 60.0, 0) + " min";
  return fixed(seconds / 3600.0, 1) + " h";
}

// Why a file made at `time` may not be used at `now` (empty when it may),
// and whether only its age is the matter (not a clock that disagrees).
struct AgeProblem {
  std::string text;
  bool too_old = false;
};

AgeProblem age_problem(UnixMillis time, UnixMillis now, double max_age_s) {
  if (time > now) {
    return {"made at " + format_utc(time) + ", after now (" + format_utc(now) +
                "): check the clock, then calibrate again",
            false};
  }
  const double age_s = static_cast<double>(now - time) / 1000.0;
  if (age_s > max_age_s) {
    return {"made at " + format_utc(time) + ", " + describe_duration(age_s) + " ago: older than the " +
                describe_duration(max_age_s) + " allowed; calibrate again",
            true};
  }
  return {};
}

struct ReadFile {
  bool present = false;
  std::string text;
  std::string problem;  // unreadable
};

ReadFile read_if_present(const std::filesystem::path& file) {
  ReadFile out;
  std::error_code error;
  out.present = std::filesystem::exists(file, error);
  if (!out.present) return out;
  auto text = io::read_text_file(file);
  if (!text) {
    out.problem = text.error().message;
  } else {
    out.text = std::move(text).value();
  }
  return out;
}

// `expired`: the result when age is the file's only problem.
template <typename Result, typename Parse, typename Judge>
CalibrationStatus judge_file(const std::filesystem::path& file, const ReadFile& read, UnixMillis now,
                             double max_age_s, Parse parse, Judge judge_residuals,
                             std::optional<Result>* result, std::optional<Result>* expired) {
  CalibrationStatus status;
  status.source = file.string();
  if (!read.problem.empty()) {
    status.reason = read.problem;
    return status;
  }
  auto parsed = parse(read.text, file.string());
  if (!parsed) {
    status.reason = parsed.error().message;
    return status;
  }
  status.time = parsed->time;
  if (!(max_age_s > 0.0)) {
    status.reason = file.string() + ": no maximum age given (must be > 0 s)";
    return status;
  }
  if (const AgeProblem age = age_problem(parsed->time, now, max_age_s); !age.text.empty()) {
    status.reason = file.string() + ": " + age.text;
    if (age.too_old && judge_residuals(*parsed).empty()) {
      status.expired = true;
      *expired = std::move(parsed).value();
    }
    return status;
  }
  if (std::string problem = judge_residuals(*parsed); !problem.empty()) {
    status.reason = file.string() + ": " + problem + "; calibrate again";
    return status;
  }
  status.valid = true;
  *result = std::move(parsed).value();
  return status;
}

std::string rcm_residual_problem(const RcmResult& rcm) {
  for (teleop::Arm arm : teleop::kArms) {
    const double spread = rcm.port_spread[teleop::index_of(arm)];
    if (spread > kMaxPortSpread) {
      return "the " + std::string(teleop::to_string(arm)) + " port's spread across frames is " +
             fixed(spread * 1000.0, 2) + " mm, over the " + fixed(kMaxPortSpread * 1000.0, 1) +
             " mm rule";
    }
  }
  return {};
}

std::string registration_residual_problem(const RegistrationResult& registration) {
  if (registration.rotation_spread > kMaxRegistrationRotationSpread) {
    return "the rotation spread across poses is " +
           fixed(math::rad_to_deg(registration.rotation_spread), 2) + " deg, over the " +
           fixed(math::rad_to_deg(kMaxRegistrationRotationSpread), 1) + " deg rule";
  }
  if (registration.translation_spread > kMaxRegistrationTranslationSpread) {
    return "the translation spread across poses is " +
           fixed(registration.translation_spread * 1000.0, 2) + " mm, over the " +
           fixed(kMaxRegistrationTranslationSpread * 1000.0, 1) + " mm rule";
  }
  return {};
}

}  // namespace

CalibrationSet load_calibration_set(const std::filesystem::path& directory, UnixMillis now,
                                    double max_age_s) {
  CalibrationSet set;
  std::error_code error;
  const bool directory_exists = std::filesystem::is_directory(directory, error);

  const std::filesystem::path rcm_path = rcm_file(directory);
  const ReadFile rcm = read_if_present(rcm_path);
  if (!rcm.present) {
    set.rcm_status.reason = "no RCM calibration in " + directory.string() +
                            (directory_exists ? " (rcm.json missing)" : " (no such directory)");
  } else {
    set.rcm_status = judge_file<RcmResult>(rcm_path, rcm, now, max_age_s, parse_rcm_file,
                                           rcm_residual_problem, &set.rcm, &set.expired_rcm);
  }

  const std::filesystem::path registration_path = registration_file(directory);
  const ReadFile registration = read_if_present(registration_path);
  set.registration_present = registration.present;
  if (!registration.present) {
    set.registration_status.reason = "none";
  } else {
    set.registration_status = judge_file<RegistrationResult>(
        registration_path, registration, now, max_age_s, parse_registration_file,
        registration_residual_problem, &set.registration, &set.expired_registration);
  }
  return set;
}

std::optional<teleop::RcmCalibration> expired_rcm_calibration(const CalibrationSet& set, teleop::Arm arm) {
  if (!set.rcm_status.expired || !set.expired_rcm) return std::nullopt;
  const Eigen::Vector3d& port = set.expired_rcm->base_p_rcm[teleop::index_of(arm)];
  if (!port.allFinite()) return std::nullopt;
  teleop::RcmCalibration out;
  out.valid = false;
  out.base_p_rcm = port;
  out.reason = "RCM calibration expired: " + set.rcm_status.reason;
  out.expired = true;
  return out;
}

}  // namespace lapsurgie::calibration
