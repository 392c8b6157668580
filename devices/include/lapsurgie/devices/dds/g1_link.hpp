#pragma once
// The Unitree G1's own low-level DDS topics (docs/g1.md "Wire format"), on
// the robot's domain: unitree_hg::msg::dds_::LowState_ on rt/lowstate and
// LowCmd_ on rt/arm_sdk (never rt/lowcmd: that one drives the legs too and
// needs the robot hung). Two ends:
//   G1CommandLink   the bridge's: reads rt/lowstate, writes rt/arm_sdk;
//   G1RobotLink     the robot's (the simulated G1): reads rt/arm_sdk, writes rt/lowstate.
// Messages go through as plain robot::g1 values, unvalidated and unsealed:
// the caller seals every LowCmd (robot::g1::seal) and checks every LowState
// (robot::g1::lowstate_problem); this layer never guesses.
//
// QoS: readers BEST_EFFORT, KEEP_LAST 1, no Deadline, so they match
// Unitree's publishers (no Deadline offered) and RELIABLE and BEST_EFFORT
// writers alike (staleness is the caller's watchdog); writers RELIABLE,
// KEEP_LAST 1, VOLATILE (matches reliable and best-effort readers), XCDR1.
// Threads and lifetime: as RobotLink (callbacks on Fast DDS threads, none
// after the destructor returns; a callback must not destroy its own link).
// No Fast DDS type appears in this header.

#include <cstdint>
#include <functional>
#include <memory>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/robot/g1_low_level.hpp"

namespace lapsurgie::devices::dds {

/// DDS topic names of the G1 (already with the rt/ prefix).
inline constexpr const char* kG1LowStateTopic = "rt/lowstate";
inline constexpr const char* kG1ArmSdkTopic = "rt/arm_sdk";

struct G1LinkStatistics {
  std::uint64_t received = 0;   ///< samples passed to the callback
  std::uint64_t published = 0;  ///< samples written
  int matched_writers = 0;      ///< of the topic read
  int matched_readers = 0;      ///< of the topic written
};

struct G1CommandCallbacks {
  /// Every rt/lowstate sample as received, with the wall clock at reception
  /// (s since the epoch); DDS thread.
  std::function<void(const robot::g1::LowState&, double received_wall)> on_lowstate;
};

/// The bridge's end. Only settings.domain_id and settings.loopback_only are used.
class G1CommandLink {
 public:
  static Expected<std::unique_ptr<G1CommandLink>> create(const DdsSettings& settings,
                                                         G1CommandCallbacks callbacks);
  virtual ~G1CommandLink() = default;
  /// Writes one rt/arm_sdk sample exactly as given (crc included). Never blocks on the network.
  virtual void publish_arm_sdk(const robot::g1::LowCmd& command) = 0;
  [[nodiscard]] virtual G1LinkStatistics statistics() const = 0;
};

struct G1RobotCallbacks {
  /// Every rt/arm_sdk sample as received (wall clock at reception); DDS thread.
  std::function<void(const robot::g1::LowCmd&, double received_wall)> on_arm_sdk;
};

/// The robot's end (the simulated G1, test peers).
class G1RobotLink {
 public:
  static Expected<std::unique_ptr<G1RobotLink>> create(const DdsSettings& settings,
                                                       G1RobotCallbacks callbacks);
  virtual ~G1RobotLink() = default;
  /// Writes one rt/lowstate sample exactly as given (crc included).
  virtual void publish_lowstate(const robot::g1::LowState& state) = 0;
  [[nodiscard]] virtual G1LinkStatistics statistics() const = 0;
};

}  // namespace lapsurgie::devices::dds
