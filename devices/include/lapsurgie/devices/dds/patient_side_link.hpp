#pragma once
// The patient side of the humanoid link, as a robot bridge or lapsurgie-sim
// speaks it: subscribes servo_cp and jaw/servo_jp per arm (and the console
// state), publishes measured_cp, measured_js, jaw/measured_js,
// tool/measured_cp per arm and operating_state. Commands are passed on as
// received (with their problems named), the simulator decides what to do.
//
// QoS: readers best effort, KEEP_LAST 1, no deadline (the command timeout is
// the simulator's: settings.command_deadline); measured writers reliable and
// offer a 10 ms Deadline, so publish_measured must run at ≥ 100 Hz (500 Hz
// intended) for the offer to hold.
// One commanding console (docs/robot-link.md): per arm, the first servo_cp
// writer matched owns that arm's servo_cp; jaw/servo_jp and console/state are
// taken only from that console (the owner's participant). Samples of any
// other writer are dropped, counted, and reported once per writer through
// on_rejected; when the owner unmatches, or nothing of its console came for
// 500 ms (a crash), the next writer heard takes over.
// Poses are in settings.base_frame (measured_cp, tool/measured_cp out).
// Threads and lifetime: callbacks run on Fast DDS threads, never inside
// publish_*; none runs once the destructor has returned (it waits for
// running ones), so a callback must not destroy its own link.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/devices/dds/messages.hpp"

namespace lapsurgie::devices::dds {

/// Which of the patient side's topics a link serves. The simulator serves
/// all; with a real G1 the robot bridge serves the arms (and its own state)
/// and the servo finger's device (or the simulated G1) the jaws.
struct PatientSideTopics {
  /// servo_cp in; measured_cp, measured_js, operating_state out; console state in.
  bool arms = true;
  /// jaw/servo_jp in; jaw/measured_js and tool/measured_cp out.
  bool jaws = true;
  /// /lapsurgie/robot/bridge_state out, /lapsurgie/robot/request in (the G1 bridge).
  bool bridge = false;
};

struct PatientSideCallbacks {
  std::function<void(teleop::Arm, const ServoCommand&)> on_servo_cp;
  /// Jaw opening command, rad, as received (stamp, value; may be out of range).
  std::function<void(teleop::Arm, double stamp, double jaw)> on_jaw;
  std::function<void(const ConsoleStateView&)> on_console_state;
  /// An operator request to the bridge ("release", "takeover"), as sent (DDS thread).
  std::function<void(const std::string& request)> on_bridge_request;
  /// A message that cannot be passed on at all (jaw without a position,
  /// console state with an unknown arm or state), and once per writer a
  /// second writer refused (its text says "a second writer was refused"):
  /// topic and why.
  std::function<void(const std::string& topic, const std::string& problem)> on_rejected;
};

struct PatientSideStatistics {
  std::uint64_t servo_received = 0;
  std::uint64_t measured_published = 0;
  int matched_command_writers = 0;   ///< servo_cp writers matched (both arms)
  std::uint64_t rejected = 0;        ///< see PatientSideCallbacks::on_rejected
  int matched_measured_readers = 0;  ///< measured_cp readers matched (both arms)
  /// Writers of servo_cp, jaw/servo_jp or console/state refused as not the
  /// commanding console's (each counted once), and their samples dropped.
  std::uint64_t second_writers_refused = 0;
  std::uint64_t second_writer_samples_dropped = 0;
};

class PatientSideLink {
 public:
  static Expected<std::unique_ptr<PatientSideLink>> create(const DdsSettings& settings,
                                                           PatientSideCallbacks callbacks,
                                                           PatientSideTopics topics = {});
  virtual ~PatientSideLink() = default;

  /// measured_cp, tool/measured_cp, measured_js and jaw/measured_js of one
  /// arm: those of the served topics (PatientSideTopics).
  virtual void publish_measured(teleop::Arm arm, const MeasuredArmOutput& measured) = 0;
  /// Ignored unless the arms are served.
  virtual void publish_operating_state(const RobotOperatingReport& report) = 0;
  /// Ignored unless the bridge's topics are served.
  virtual void publish_bridge_state(const BridgeStateView& state) = 0;
  [[nodiscard]] virtual PatientSideStatistics statistics() const = 0;
};

}  // namespace lapsurgie::devices::dds
