#pragma once
// The Unitree G1's low-level messages (unitree_hg LowCmd_ / LowState_) as
// plain C++ values, the robot's CRC over them and the checks every received
// LowState_ passes (docs/g1.md "Wire format"). No DDS here: devices converts
// these to and from the generated DDS types; the bridge's controller and the
// simulated G1 work on them.
//
// The CRC is Unitree's crc32_core over the C struct as the robot lays it out
// in memory (little endian, natural alignment, padding bytes zero): sizeof
// LowCmd_ = 1004 bytes (250 words, the last one the crc itself, left out),
// sizeof LowState_ = 2092 (523 words, likewise).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::robot::g1 {

inline constexpr std::size_t kMotorCount = 35;      ///< motor_cmd[] / motor_state[] length
inline constexpr std::size_t kArmJointCount = 7;    ///< per arm
inline constexpr std::size_t kWaistJointCount = 3;  ///< yaw, roll, pitch
inline constexpr std::size_t kWaistFirstMotor = 12;
inline constexpr std::size_t kLeftArmFirstMotor = 15;
inline constexpr std::size_t kRightArmFirstMotor = 22;
/// motor_cmd[29].q of rt/arm_sdk: the weight 0…1 of our command against the
/// robot's own upper-body controller.
inline constexpr std::size_t kWeightMotor = 29;
/// MotorCmd_.mode that enables a motor.
inline constexpr std::uint8_t kMotorEnabled = 1;
/// mode_machine of the 29-DoF G1, revision 1.0 (URDF g1_29dof_rev_1_0).
inline constexpr std::uint8_t kModeMachineG1_29DofRev10 = 5;

inline constexpr std::size_t kLowCmdSize = 1004;
inline constexpr std::size_t kLowStateSize = 2092;

/// motor index of an arm's joint j (0 shoulder pitch … 6 wrist yaw).
constexpr std::size_t arm_motor(teleop::Arm arm, std::size_t joint) {
  return (arm == teleop::Arm::left ? kLeftArmFirstMotor : kRightArmFirstMotor) + joint;
}

struct MotorCmd {
  std::uint8_t mode = 0;
  float q = 0.0F;    ///< rad
  float dq = 0.0F;   ///< rad/s
  float tau = 0.0F;  ///< N·m, feed-forward
  float kp = 0.0F;
  float kd = 0.0F;
  std::uint32_t reserve = 0;
};

struct LowCmd {
  std::uint8_t mode_pr = 0;
  std::uint8_t mode_machine = 0;
  std::array<MotorCmd, kMotorCount> motor_cmd{};
  std::array<std::uint32_t, 4> reserve{};
  std::uint32_t crc = 0;
};

struct MotorState {
  std::uint8_t mode = 0;
  float q = 0.0F;
  float dq = 0.0F;
  float ddq = 0.0F;
  float tau_est = 0.0F;
  std::array<std::int16_t, 2> temperature{};
  float vol = 0.0F;
  std::array<std::uint32_t, 2> sensor{};
  std::uint32_t motorstate = 0;
  std::array<std::uint32_t, 4> reserve{};
};

struct ImuState {
  std::array<float, 4> quaternion{1.0F, 0.0F, 0.0F, 0.0F};  ///< w, x, y, z as Unitree sends it
  std::array<float, 3> gyroscope{};
  std::array<float, 3> accelerometer{};
  std::array<float, 3> rpy{};
  std::int16_t temperature = 0;
};

struct LowState {
  std::array<std::uint32_t, 2> version{};
  std::uint8_t mode_pr = 0;
  std::uint8_t mode_machine = 0;
  std::uint32_t tick = 0;
  ImuState imu_state;
  std::array<MotorState, kMotorCount> motor_state{};
  std::array<std::uint8_t, 40> wireless_remote{};
  std::array<std::uint32_t, 4> reserve{};
  std::uint32_t crc = 0;
};

/// Unitree's crc32_core: polynomial 0x04C11DB7, MSB first, one 32-bit word
/// at a time, start 0xFFFFFFFF, no final xor (not zlib's CRC-32).
std::uint32_t crc32_core(std::span<const std::uint32_t> words);

/// The message as the robot's C struct lays it out, padding zero.
std::array<std::uint8_t, kLowCmdSize> c_layout(const LowCmd& msg);
std::array<std::uint8_t, kLowStateSize> c_layout(const LowState& msg);

/// crc32_core over every word of the C layout but the last (the crc).
std::uint32_t compute_crc(const LowCmd& msg);
std::uint32_t compute_crc(const LowState& msg);

/// Sets msg.crc (every LowCmd_ is sealed before it is written).
void seal(LowCmd& msg);
void seal(LowState& msg);

/// Why a received LowState_ must not be used, or nothing: a CRC that does
/// not match (both values in hex), a mode_machine other than
/// `expected_mode_machine` (the message names both numbers and variants,
/// `urdf_variant` being the URDF's), a non-finite q/dq/tau_est of any motor
/// or a non-finite IMU value (quaternion, gyroscope, accelerometer, rpy).
std::optional<std::string> lowstate_problem(const LowState& msg, std::uint8_t expected_mode_machine,
                                            const std::string& urdf_variant);

/// The robot variant a mode_machine names ("g1_29dof_rev_1_0"), or nothing.
std::optional<std::string> variant_of_mode_machine(std::uint8_t mode_machine);
/// The mode_machine of a URDF variant (its <robot name>), or nothing.
std::optional<std::uint8_t> mode_machine_of_variant(const std::string& urdf_robot_name);

}  // namespace lapsurgie::robot::g1
