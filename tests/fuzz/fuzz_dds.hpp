#pragma once
// Raw CDR bytes into a generated DDS type, as a DataReader's take does;
// and a TeleopCycle with both arms engaged, to take what the links pass on.

#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <nlohmann/json.hpp>

#include "fuzz_common.hpp"
#include "lapsurgie/common/sanitize_text.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"

namespace lapsurgie::fuzz {

/// Deserialises `data` (encapsulation header first, as on the wire) with the
/// generated PubSubType. A throw counts as a refusal: the links' listeners
/// catch what take_next_sample throws (devices/src/dds/single_writer.hpp).
template <typename PubSubType>
bool deserialize(const std::uint8_t* data, std::size_t size, typename PubSubType::type& msg) {
  static PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, &msg);
  } catch (...) {
    return false;
  }
}

/// Peer text as the links pass it on: sanitised, and then what
/// sanitize_text.hpp promises: bounded, no control characters, valid UTF-8.
inline std::string checked_peer_text(std::string_view text) {
  std::string clean = sanitize_peer_text(text);
  check(clean.size() <= kPeerTextMaxBytes + 3, "sanitised peer text over its bound");  // + "…"
  for (const char c : clean) {
    const auto byte = static_cast<unsigned char>(c);
    check(byte >= 0x20 && byte != 0x7f, "sanitised peer text holds a control character");
  }
  try {
    (void)nlohmann::json(clean).dump();
  } catch (...) {
    check(false, "sanitised peer text is not valid UTF-8");
  }
  return clean;
}

/// A refusal's message as the links count and report it (logs, JSON
/// reports): one line, valid UTF-8.
inline void check_reportable(const std::string& message) {
  check(message.find('\n') == std::string::npos, "a refusal message spans lines");
  try {
    (void)nlohmann::json(message).dump();
  } catch (...) {
    check(false, "a refusal message is not valid UTF-8 (its report would throw)");
  }
}

/// The wall clock the fuzzed sample "arrived" at.
inline constexpr std::int64_t kReceiveWallNs = 1'790'000'000'000'000'000;

/// The shipped configuration's cycle, robot enabled and ready, operator
/// present, both arms asked to engage at a neutral master pose: the state in
/// which a received sample matters most.
class EngagedCycle {
 public:
  EngagedCycle() : cycle_(teleop::default_config()) {
    cycle_.set_robot_operating_state(teleop::RobotOperatingState::enabled);
    cycle_.set_robot_readiness(true, false);
    teleop::Pedals pedals;
    pedals.operator_present = true;
    cycle_.set_pedals(pedals);
    for (const teleop::Arm arm : teleop::kArms) {
      cycle_.on_measured_state(arm, 0.0);
      teleop::MasterSample sample;
      sample.t = 0.0;
      cycle_.on_master_sample(arm, sample);
      cycle_.request_engage(arm, true);
    }
    record(cycle_.step(0.0));
  }
  /// The loop time of the fuzzed sample: one cycle after the setup.
  [[nodiscard]] double sample_t() const { return period(); }
  /// Built once per run; each input works on a copy (as fast as it gets,
  /// and every input starts from the same state).
  static const EngagedCycle& prototype() {
    static const EngagedCycle engaged;
    return engaged;
  }
  teleop::TeleopCycle& cycle() { return cycle_; }
  /// Steps past the sample and checks what every published command must
  /// hold whatever came in: finite, and within the wrist step limit of the
  /// previous one (docs/teleop.md).
  void step_and_check() {
    for (int i = 1; i <= 3; ++i) record(cycle_.step(i * period()));
  }

 private:
  [[nodiscard]] double period() const { return 1.0 / cycle_.config().loop_rate; }
  void record(const teleop::CycleResult& result) {
    const double limit = cycle_.config().limits.wrist_step_speed * period() + 1e-9;  // 1e-9 m: rounding
    for (const teleop::Arm arm : teleop::kArms) {
      const teleop::ArmCycle& out = result.arm(arm);
      if (!out.published) continue;
      check(out.base_T_ee.matrix().allFinite() && std::isfinite(out.jaw), "a published command is not finite");
      auto& previous = last_[teleop::index_of(arm)];
      if (previous) {
        check((out.base_T_ee.translation() - previous->translation()).norm() <= limit,
              "a published wrist step exceeds the step limit");
      }
      previous = out.base_T_ee;
    }
  }
  teleop::TeleopCycle cycle_;
  std::array<std::optional<Eigen::Isometry3d>, 2> last_;
};

}  // namespace lapsurgie::fuzz
