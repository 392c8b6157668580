#pragma once
// Private to the supervisor's sources (supervisor.cpp, supervisor_validation.cpp,
// supervisor_reports.cpp): tolerances, unit factors and the wording helpers
// they share. Not part of the public interface.

#include <bitset>
#include <cstddef>
#include <string>

#include "lapsurgie/teleop/fault_table.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::teleop::detail {

/// How far RᵀR may be from I for a master pose or a command to count as a rotation.
inline constexpr double kRotationTolerance = 1e-6;
inline constexpr double kMillimetresPerMetre = 1000.0;
inline constexpr double kMillisecondsPerSecond = 1000.0;

/// printf into an event's text (no allocation; cut at its capacity).
__attribute__((format(printf, 1, 2))) EventText printf_string(const char* format, ...);

inline std::size_t index_of(FaultCause cause) { return static_cast<std::size_t>(cause); }

inline bool is_engaged_or_clutched(ArmState state) {
  return state == ArmState::engaged || state == ArmState::clutched;
}

/// The subjects of the set causes, in table order, comma-separated.
EventText list_subjects(const std::bitset<kFaultCauseCount>& causes);

}  // namespace lapsurgie::teleop::detail
