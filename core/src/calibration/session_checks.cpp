#include "calibration/session_checks.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace lapsurgie::calibration {

std::string_view to_string(FrameVerdict verdict) {
  switch (verdict) {
    case FrameVerdict::kept: return "kept";
    case FrameVerdict::too_few_markers: return "too_few_markers";
    case FrameVerdict::blurred: return "blurred";
    case FrameVerdict::inconsistent: return "inconsistent";
    case FrameVerdict::duplicate_view: return "duplicate_view";
    case FrameVerdict::no_pose: return "no_pose";
  }
  return "no_pose";
}

namespace detail {

std::string number(double value, int digits) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << value;
  return text.str();
}

std::optional<Refusal> check_count(int seen, int needed, const char* what, const char* advice) {
  if (seen >= needed) return std::nullopt;
  std::ostringstream text;
  text << seen << " " << what << " seen, " << needed << " needed: " << advice;
  return Refusal{FrameVerdict::too_few_markers, text.str()};
}

std::optional<Refusal> check_sharpness(double sharpness, double needed) {
  if (sharpness >= needed) return std::nullopt;
  return Refusal{FrameVerdict::blurred, "image blurred (sharpness " + number(sharpness, 0) + ", needs " +
                                            number(needed, 0) + "): hold the board still / focus"};
}

FrameCheck refuse(Refusal refusal, Detection detection, int& refused, std::string& last_reason) {
  FrameCheck check;
  check.verdict = refusal.verdict;
  check.reason = std::move(refusal.reason);
  check.detection = std::move(detection);
  ++refused;
  last_reason = check.reason;
  return check;
}

}  // namespace detail
}  // namespace lapsurgie::calibration
