#pragma once
// The console's side of the humanoid link (interfaces.md "Humanoid side"):
// publishes servo_cp, jaw/servo_jp, tool/setpoint_cp per arm and the console
// state; subscribes measured_cp per arm and the robot's operating_state
// (measured_js and jaw/measured_js have no consumer in the console yet, so
// no reader is created for them). Measured-state readers request the Deadline
// QoS of the settings; a missed deadline is reported to the callbacks, which
// feed the supervisor's link-loss fault. Incoming data is validated here
// (finite, unit quaternions, frame settings.base_frame); what fails is counted and
// reported, never passed on. No Fast DDS type appears in this header.
//
// Threads and lifetime: every callback runs on a Fast DDS thread (receive
// threads for data, the participant's timer thread for deadlines), never in
// the caller of publish_*; callbacks of different topics may run
// concurrently. No callback runs once the destructor has returned (it waits
// for running ones), so a callback must not destroy its own link. Links
// share one DDS participant per domain per process.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/dds/command_frame.hpp"
#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/devices/dds/messages.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"

namespace lapsurgie::devices::dds {

struct RobotLinkCallbacks {
  /// A valid measured wrist pose (DDS thread), only while that arm's
  /// servo_cp writer has a matched reader: the link is up both ways.
  std::function<void(teleop::Arm, const MeasuredArm&)> on_measured;
  std::function<void(const RobotOperatingReport&)> on_operating_state;
  /// Valid measured_js (names and finite positions of equal length) and
  /// jaw/measured_js (one finite position, rad) of an arm (DDS thread).
  std::function<void(teleop::Arm, const MeasuredJoints&)> on_measured_joints;
  std::function<void(teleop::Arm, double stamp, double jaw)> on_measured_jaw;
  /// A valid /lapsurgie/robot/bridge_state of the G1 bridge (DDS thread).
  std::function<void(const BridgeStateView&)> on_bridge_state;
  /// No measured state within the deadline (DDS thread).
  std::function<void(teleop::Arm)> on_deadline_missed;
  /// A received message that failed validation: its topic (ROS name, e.g.
  /// "/lapsurgie/left/measured_cp") and why (DDS thread).
  std::function<void(const std::string& topic, const std::string& problem)> on_rejected;
};

struct RobotLinkStatistics {
  std::uint64_t servo_published = 0;           ///< servo_cp samples written (both arms)
  std::uint64_t measured_received = 0;         ///< valid measured_cp passed on
  std::uint64_t measured_rejected = 0;         ///< measured_cp that failed validation
  /// Valid measured_cp held back: no servo_cp reader matched that arm yet
  /// (the robot cannot hear the console, so its link is not up).
  std::uint64_t measured_while_unheard = 0;
  std::uint64_t deadline_missed = 0;           ///< one per missed period per arm
  std::uint64_t operating_state_received = 0;  ///< valid operating_state passed on
  int matched_command_readers = 0;  ///< servo_cp readers matched (both arms)
  int matched_measured_writers = 0;  ///< measured_cp writers matched (both arms)
  std::uint64_t operating_state_rejected = 0;  ///< unknown state text
  std::uint64_t joints_received = 0;           ///< valid measured_js and jaw/measured_js
  std::uint64_t joints_rejected = 0;
  std::uint64_t bridge_state_received = 0;
  std::uint64_t bridge_state_rejected = 0;
};

class RobotLink {
 public:
  static Expected<std::unique_ptr<RobotLink>> create(const DdsSettings& settings,
                                                     RobotLinkCallbacks callbacks);
  virtual ~RobotLink() = default;

  /// Publishes the commands of one cycle: for each arm whose command is
  /// `published`, servo_cp (header stamp = the arm's `master_stamp_ns`, the
  /// source time of the master sample it realises; frame settings.base_frame),
  /// jaw/servo_jp and tool/setpoint_cp. Called by one thread at a time: the
  /// session's publisher thread, never the real-time loop (write() on a
  /// RELIABLE writer takes locks Fast DDS's own threads hold, without
  /// priority inheritance).
  virtual void publish_commands(const CommandFrame& frame) = 0;
  /// The same thread as publish_commands.
  virtual void publish_console_state(const ConsoleStateView& state) = 0;
  /// An operator request to the robot bridge: "release" or "takeover"
  /// (lapsurgie_msgs/BridgeRequest, reliable). Any thread.
  virtual void publish_bridge_request(const std::string& request) = 0;
  [[nodiscard]] virtual RobotLinkStatistics statistics() const = 0;
};

}  // namespace lapsurgie::devices::dds
