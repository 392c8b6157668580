#pragma once
// Private to core/calibration: the frame checks the three sessions share,
// each giving the refusal a technician reads.

#include <optional>
#include <string>

#include "lapsurgie/calibration/sessions.hpp"

namespace lapsurgie::calibration::detail {

/// A refusal, or nothing when the frame passes.
struct Refusal {
  FrameVerdict verdict;
  std::string reason;
};

/// "3 markers seen, 4 needed: show the whole board" when `seen` < `needed`.
std::optional<Refusal> check_count(int seen, int needed, const char* what, const char* advice);

/// "image blurred (sharpness 12, needs 40): hold the board still / focus".
std::optional<Refusal> check_sharpness(double sharpness, double needed);

/// A refused frame with its detection: counts it and keeps its reason.
FrameCheck refuse(Refusal refusal, Detection detection, int& refused, std::string& last_reason);

/// Number with `digits` decimals.
std::string number(double value, int digits);

}  // namespace lapsurgie::calibration::detail
