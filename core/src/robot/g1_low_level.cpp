#include "lapsurgie/robot/g1_low_level.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <utility>

namespace lapsurgie::robot::g1 {
namespace {

// The robot's C structs (docs/g1.md "Wire format") as laid out by GCC on
// x86-64 and aarch64: every member at its natural alignment, little endian.
// The CRC runs over these bytes, so every offset is spelt out here and the
// padding stays zero (a stray padding byte gives a CRC the robot drops).
namespace motor_cmd {
constexpr std::size_t kMode = 0;  // uint8, then 3 padding bytes
constexpr std::size_t kQ = 4;
constexpr std::size_t kDq = 8;
constexpr std::size_t kTau = 12;
constexpr std::size_t kKp = 16;
constexpr std::size_t kKd = 20;
constexpr std::size_t kReserve = 24;
constexpr std::size_t kSize = 28;
static_assert(kReserve + 4 == kSize);
}  // namespace motor_cmd

namespace low_cmd {
constexpr std::size_t kModePr = 0;
constexpr std::size_t kModeMachine = 1;  // then 2 padding bytes
constexpr std::size_t kMotorCmd = 4;
constexpr std::size_t kReserve = kMotorCmd + kMotorCount * motor_cmd::kSize;
constexpr std::size_t kCrc = kReserve + 4 * 4;
static_assert(kReserve == 984 && kCrc == 1000);
static_assert(kCrc + 4 == kLowCmdSize);
}  // namespace low_cmd

namespace motor_state {
constexpr std::size_t kMode = 0;  // uint8, then 3 padding bytes
constexpr std::size_t kQ = 4;
constexpr std::size_t kDq = 8;
constexpr std::size_t kDdq = 12;
constexpr std::size_t kTauEst = 16;
constexpr std::size_t kTemperature = 20;  // int16[2]
constexpr std::size_t kVol = 24;
constexpr std::size_t kSensor = 28;  // uint32[2]
constexpr std::size_t kMotorstate = 36;
constexpr std::size_t kReserve = 40;  // uint32[4]
constexpr std::size_t kSize = 56;
static_assert(kReserve + 4 * 4 == kSize);
}  // namespace motor_state

namespace imu {
constexpr std::size_t kQuaternion = 0;  // float[4]
constexpr std::size_t kGyroscope = 16;  // float[3]
constexpr std::size_t kAccelerometer = 28;
constexpr std::size_t kRpy = 40;
constexpr std::size_t kTemperature = 52;  // int16, then 2 padding bytes (struct alignment 4)
constexpr std::size_t kSize = 56;
static_assert(kRpy + 3 * 4 == kTemperature && kTemperature + 2 + 2 == kSize);
}  // namespace imu

namespace low_state {
constexpr std::size_t kVersion = 0;  // uint32[2]
constexpr std::size_t kModePr = 8;
constexpr std::size_t kModeMachine = 9;  // then 2 padding bytes
constexpr std::size_t kTick = 12;
constexpr std::size_t kImuState = 16;
constexpr std::size_t kMotorState = kImuState + imu::kSize;
constexpr std::size_t kWirelessRemote = kMotorState + kMotorCount * motor_state::kSize;
constexpr std::size_t kReserve = kWirelessRemote + 40;
constexpr std::size_t kCrc = kReserve + 4 * 4;
static_assert(kMotorState == 72 && kWirelessRemote == 2032 && kReserve == 2072 && kCrc == 2088);
static_assert(kCrc + 4 == kLowStateSize);
}  // namespace low_state

/// Writes little-endian values at given offsets into a zeroed buffer, so
/// every byte not written (the padding) is zero.
template <std::size_t N>
class LayoutWriter {
 public:
  void u8(std::size_t at, std::uint8_t v) { bytes_.at(at) = v; }
  void u16(std::size_t at, std::uint16_t v) {
    for (std::size_t i = 0; i < 2; ++i) bytes_.at(at + i) = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void i16(std::size_t at, std::int16_t v) { u16(at, std::bit_cast<std::uint16_t>(v)); }
  void u32(std::size_t at, std::uint32_t v) {
    for (std::size_t i = 0; i < 4; ++i) bytes_.at(at + i) = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void f32(std::size_t at, float v) { u32(at, std::bit_cast<std::uint32_t>(v)); }
  template <std::size_t M>
  void u32s(std::size_t at, const std::array<std::uint32_t, M>& v) {
    for (std::size_t i = 0; i < M; ++i) u32(at + 4 * i, v[i]);
  }
  template <std::size_t M>
  void f32s(std::size_t at, const std::array<float, M>& v) {
    for (std::size_t i = 0; i < M; ++i) f32(at + 4 * i, v[i]);
  }
  [[nodiscard]] const std::array<std::uint8_t, N>& bytes() const { return bytes_; }

 private:
  std::array<std::uint8_t, N> bytes_{};
};

/// crc32_core over the words of a C layout but the last (the crc member):
/// the words as the robot's little-endian CPU reads them.
template <std::size_t N>
std::uint32_t crc_of_layout(const std::array<std::uint8_t, N>& bytes) {
  static_assert(N % 4 == 0);
  std::array<std::uint32_t, N / 4 - 1> words{};
  for (std::size_t w = 0; w < words.size(); ++w) {
    std::uint32_t word = 0;
    for (std::size_t i = 0; i < 4; ++i) word |= static_cast<std::uint32_t>(bytes[4 * w + i]) << (8 * i);
    words[w] = word;
  }
  return crc32_core(words);
}

std::string hex32(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08X", static_cast<unsigned>(v));
  return text;
}

template <std::size_t N>
std::optional<std::string> first_non_finite(std::string_view what, const std::array<float, N>& values) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(values[i])) {
      return std::string(what) + "[" + std::to_string(i) + "] is not finite";
    }
  }
  return std::nullopt;
}

constexpr std::string_view kVariantG1_29DofRev10 = "g1_29dof_rev_1_0";

}  // namespace

std::uint32_t crc32_core(std::span<const std::uint32_t> words) {
  constexpr std::uint32_t kPolynomial = 0x04C11DB7U;
  std::uint32_t crc = 0xFFFFFFFFU;
  for (const std::uint32_t word : words) {
    // Unitree's bit loop, MSB first: shift (reducing by the polynomial when
    // the top bit falls out), then fold the data bit in by the polynomial.
    for (int bit = 31; bit >= 0; --bit) {
      crc = (crc & 0x80000000U) != 0 ? (crc << 1) ^ kPolynomial : crc << 1;
      if (((word >> bit) & 1U) != 0) crc ^= kPolynomial;
    }
  }
  return crc;
}

std::array<std::uint8_t, kLowCmdSize> c_layout(const LowCmd& msg) {
  LayoutWriter<kLowCmdSize> out;
  out.u8(low_cmd::kModePr, msg.mode_pr);
  out.u8(low_cmd::kModeMachine, msg.mode_machine);
  for (std::size_t m = 0; m < kMotorCount; ++m) {
    const MotorCmd& c = msg.motor_cmd[m];
    const std::size_t at = low_cmd::kMotorCmd + m * motor_cmd::kSize;
    out.u8(at + motor_cmd::kMode, c.mode);
    out.f32(at + motor_cmd::kQ, c.q);
    out.f32(at + motor_cmd::kDq, c.dq);
    out.f32(at + motor_cmd::kTau, c.tau);
    out.f32(at + motor_cmd::kKp, c.kp);
    out.f32(at + motor_cmd::kKd, c.kd);
    out.u32(at + motor_cmd::kReserve, c.reserve);
  }
  out.u32s(low_cmd::kReserve, msg.reserve);
  out.u32(low_cmd::kCrc, msg.crc);
  return out.bytes();
}

std::array<std::uint8_t, kLowStateSize> c_layout(const LowState& msg) {
  LayoutWriter<kLowStateSize> out;
  out.u32s(low_state::kVersion, msg.version);
  out.u8(low_state::kModePr, msg.mode_pr);
  out.u8(low_state::kModeMachine, msg.mode_machine);
  out.u32(low_state::kTick, msg.tick);
  const ImuState& s = msg.imu_state;
  out.f32s(low_state::kImuState + imu::kQuaternion, s.quaternion);
  out.f32s(low_state::kImuState + imu::kGyroscope, s.gyroscope);
  out.f32s(low_state::kImuState + imu::kAccelerometer, s.accelerometer);
  out.f32s(low_state::kImuState + imu::kRpy, s.rpy);
  out.i16(low_state::kImuState + imu::kTemperature, s.temperature);
  for (std::size_t m = 0; m < kMotorCount; ++m) {
    const MotorState& ms = msg.motor_state[m];
    const std::size_t at = low_state::kMotorState + m * motor_state::kSize;
    out.u8(at + motor_state::kMode, ms.mode);
    out.f32(at + motor_state::kQ, ms.q);
    out.f32(at + motor_state::kDq, ms.dq);
    out.f32(at + motor_state::kDdq, ms.ddq);
    out.f32(at + motor_state::kTauEst, ms.tau_est);
    out.i16(at + motor_state::kTemperature, ms.temperature[0]);
    out.i16(at + motor_state::kTemperature + 2, ms.temperature[1]);
    out.f32(at + motor_state::kVol, ms.vol);
    out.u32s(at + motor_state::kSensor, ms.sensor);
    out.u32(at + motor_state::kMotorstate, ms.motorstate);
    out.u32s(at + motor_state::kReserve, ms.reserve);
  }
  for (std::size_t i = 0; i < msg.wireless_remote.size(); ++i) {
    out.u8(low_state::kWirelessRemote + i, msg.wireless_remote[i]);
  }
  out.u32s(low_state::kReserve, msg.reserve);
  out.u32(low_state::kCrc, msg.crc);
  return out.bytes();
}

std::uint32_t compute_crc(const LowCmd& msg) { return crc_of_layout(c_layout(msg)); }
std::uint32_t compute_crc(const LowState& msg) { return crc_of_layout(c_layout(msg)); }

void seal(LowCmd& msg) { msg.crc = compute_crc(msg); }
void seal(LowState& msg) { msg.crc = compute_crc(msg); }

std::optional<std::string> lowstate_problem(const LowState& msg, std::uint8_t expected_mode_machine,
                                            const std::string& urdf_variant) {
  // The CRC first: a corrupted message says nothing trustworthy about the rest.
  if (const std::uint32_t computed = compute_crc(msg); computed != msg.crc) {
    return "LowState_ CRC mismatch: received " + hex32(msg.crc) + ", computed " + hex32(computed);
  }
  if (msg.mode_machine != expected_mode_machine) {
    const auto variant = variant_of_mode_machine(msg.mode_machine);
    return "mode_machine " + std::to_string(msg.mode_machine) + " (" + variant.value_or("unknown variant") +
           ") does not match the URDF " + urdf_variant + " (mode_machine " +
           std::to_string(expected_mode_machine) + ")";
  }
  for (std::size_t m = 0; m < kMotorCount; ++m) {
    const MotorState& s = msg.motor_state[m];
    const std::pair<const char*, float> values[] = {{"q", s.q}, {"dq", s.dq}, {"tau_est", s.tau_est}};
    for (const auto& [name, value] : values) {
      if (!std::isfinite(value)) return "motor_state[" + std::to_string(m) + "]." + name + " is not finite";
    }
  }
  const ImuState& imu = msg.imu_state;
  if (auto bad = first_non_finite("imu_state.quaternion", imu.quaternion)) return bad;
  if (auto bad = first_non_finite("imu_state.gyroscope", imu.gyroscope)) return bad;
  if (auto bad = first_non_finite("imu_state.accelerometer", imu.accelerometer)) return bad;
  if (auto bad = first_non_finite("imu_state.rpy", imu.rpy)) return bad;
  return std::nullopt;
}

std::optional<std::string> variant_of_mode_machine(std::uint8_t mode_machine) {
  if (mode_machine == kModeMachineG1_29DofRev10) return std::string(kVariantG1_29DofRev10);
  return std::nullopt;
}

std::optional<std::uint8_t> mode_machine_of_variant(const std::string& urdf_robot_name) {
  if (urdf_robot_name == kVariantG1_29DofRev10) return kModeMachineG1_29DofRev10;
  return std::nullopt;
}

}  // namespace lapsurgie::robot::g1
