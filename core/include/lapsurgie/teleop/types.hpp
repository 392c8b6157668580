#pragma once
// Vocabulary of the teleoperation core (teleop.md): arms, master samples,
// pedals, arm states and supervisor events. SI units; time in seconds on the
// loop's clock (double: the replay and tests inject it).

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "lapsurgie/common/bounded_text.hpp"

namespace lapsurgie::teleop {

enum class Arm { left = 0, right = 1 };
inline constexpr std::array<Arm, 2> kArms{Arm::left, Arm::right};
inline constexpr std::size_t index_of(Arm arm) { return static_cast<std::size_t>(arm); }
inline constexpr std::string_view to_string(Arm arm) { return arm == Arm::left ? "left" : "right"; }
std::optional<Arm> arm_from_string(std::string_view name);

/// One sample of one master manipulator, as received (not yet validated).
struct MasterSample {
  double t = 0.0;                 ///< s, receive time on the loop clock
  Eigen::Isometry3d master_T_m = Eigen::Isometry3d::Identity();  ///< pose in the master base frame
  double gripper = 0.0;           ///< rad
  /// The source's own time of the sample (header stamp: system clock, ns
  /// since the epoch; 0 if unknown), carried exactly to the command it
  /// produces so that a peer can tell its own sample and measure latency.
  /// Integer nanoseconds: a double of epoch seconds cannot hold them.
  std::int64_t stamp_ns = 0;
  /// System clock (ns since the epoch) when the sample was received; with
  /// stamp_ns it tells a stamp from the future (0 if unknown: not checked).
  std::int64_t receive_wall_ns = 0;
  /// Whether `gripper` is a real reading. A source whose gripper comes on a
  /// topic of its own (the dVRK) says false until the first one arrives.
  bool gripper_valid = true;
  /// Loop time the gripper value was received, when it comes on a topic of
  /// its own; none: it came with the pose (at t). A stale gripper holds the jaw.
  std::optional<double> gripper_t = std::nullopt;
};

/// Foot pedals (dVRK console buttons or their keyboard stand-ins).
struct Pedals {
  bool clutch = false;
  bool operator_present = false;
  bool camera = false;
  /// Quick taps of the released clutch so far (dVRK's CLICKED, buttons[0] = 2:
  /// a momentary press). A count, not a level, so that a tap survives
  /// being coalesced with later pedal states; each new one re-anchors the
  /// engaged arms (docs/dvrk.md).
  std::uint32_t clutch_taps = 0;
};

enum class ArmState { disabled, ready, engaged, clutched, fault };
constexpr std::string_view to_string(ArmState state) {
  switch (state) {
    case ArmState::disabled: return "disabled";
    case ArmState::ready: return "ready";
    case ArmState::engaged: return "engaged";
    case ArmState::clutched: return "clutched";
    case ArmState::fault: return "fault";
  }
  return "fault";
}

/// Event names and messages are text of a fixed capacity: the loop writes
/// them without allocating (docs/teleop.md "The loop thread"); a longer message is
/// cut and ends with "...".
using EventName = BoundedText<48>;
using EventText = BoundedText<320>;

/// Something the supervisor reports: a name for machines, a message for people.
struct Event {
  double t = 0.0;
  std::optional<Arm> arm;  ///< none for console-wide events
  EventName name;          ///< e.g. "master_stale"
  EventText message;       ///< e.g. "left master sample 32 ms old (limit 20 ms): holding"
  bool latches = false;    ///< a fault that needs an acknowledge
};

}  // namespace lapsurgie::teleop
