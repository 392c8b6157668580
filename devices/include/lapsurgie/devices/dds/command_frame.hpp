#pragma once
// What one teleoperation cycle sends to the robot side: each arm's command
// (servo_cp, jaw/servo_jp, tool/setpoint_cp) and what the console state
// says. Trivially copyable and of a fixed size: the loop thread copies it
// into a lock-free slot (lapsurgie/common/latest_slot.hpp) and a publisher
// thread writes it to DDS, so the loop never calls DDS itself.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <type_traits>

#include "lapsurgie/kinematics/status.hpp"
#include "lapsurgie/teleop/supervisor.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::devices::dds {

/// A rigid transform stored as its 4×4 matrix (column-major, Eigen's
/// order): Eigen's own types are not trivially copyable.
struct FramePose {
  std::array<double, 16> matrix{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

  static FramePose from(const Eigen::Isometry3d& a_T_b) {
    FramePose pose;
    Eigen::Map<Eigen::Matrix4d>(pose.matrix.data()) = a_T_b.matrix();
    return pose;
  }
  [[nodiscard]] Eigen::Isometry3d isometry() const {
    Eigen::Isometry3d a_T_b;
    a_T_b.matrix() = Eigen::Map<const Eigen::Matrix4d>(matrix.data());
    return a_T_b;
  }
};

/// One arm in one cycle (teleop::ArmCycle's fields that leave the console).
struct ArmCommand {
  bool published = false;  ///< a command goes out (the rest of the command is valid)
  bool fresh = false;      ///< this cycle's solution (false: a re-published hold)
  FramePose base_T_ee;     ///< commanded wrist pose (servo_cp)
  FramePose base_T_tt;     ///< tip target (tool/setpoint_cp)
  double jaw = 0.0;        ///< rad (jaw/servo_jp)
  /// Source stamp (ns) of the master sample the command realises; 0: none
  /// (the link stamps it with the wall clock).
  std::int64_t master_stamp_ns = 0;
  // For the console state (lapsurgie_msgs/ArmStatus):
  teleop::ArmState state = teleop::ArmState::disabled;
  double theta1 = 0.0, theta2 = 0.0, insertion = 0.0;
  std::optional<kinematics::Status> inverse_status;  ///< when a solve ran
};

struct CommandFrame {
  std::uint64_t cycle = 0;     ///< the session's cycle count (1 = first)
  std::int64_t stamp_ns = 0;   ///< wall clock of the cycle (console state stamp)
  std::array<ArmCommand, 2> arms;
  // Console-wide, for lapsurgie_msgs/ConsoleState:
  bool operator_present = false;
  bool clutch = false;
  teleop::RobotOperatingState robot = teleop::RobotOperatingState::disabled;
  /// A console state is due with this frame (its period, or events).
  bool console_state_due = false;
  /// The cycle had events: status_text is its last event's message.
  bool new_status = false;
  teleop::EventText status_text;

  [[nodiscard]] const ArmCommand& arm(teleop::Arm a) const { return arms[teleop::index_of(a)]; }
  [[nodiscard]] ArmCommand& arm(teleop::Arm a) { return arms[teleop::index_of(a)]; }
};
static_assert(std::is_trivially_copyable_v<CommandFrame>, "copied into a lock-free slot by the loop thread");

}  // namespace lapsurgie::devices::dds
