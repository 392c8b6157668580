#pragma once
// What the GUI may do with a running teleoperation session: read its
// telemetry and events, and forward the operator's actions. Nothing here
// decides what is published (the supervisor does); the GUI holds a
// ConsoleControl& and never the loop itself. TeleopSession implements it.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/dds/robot_link.hpp"
#include "lapsurgie/teleop/teleop_loop_thread.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::devices {

/// The link as the Link panel shows it (the per-arm ages are in the telemetry).
struct LinkStatus {
  int domain_id = 0;
  std::string master_description;     ///< "dVRK over DDS domain 0 (MTML, MTMR)"
  double configured_loop_rate = 0.0;  ///< Hz
  bool loop_realtime = false;         ///< the loop thread got SCHED_FIFO
  std::uint64_t master_samples = 0;   ///< received from the master input
  std::uint64_t deadline_missed = 0;  ///< measured_cp deadlines the transport reported
  std::uint64_t rejected_inputs = 0;  ///< messages that failed validation at the edge
  dds::RobotLinkStatistics link;
};

/// A bridge state and its arrival time on the loop clock (s).
struct TimedBridgeState {
  double received = 0.0;
  dds::BridgeStateView state;
};

class ConsoleControl {
 public:
  virtual ~ConsoleControl() = default;

  // ---- operator actions (forwarded to the loop; the supervisor decides) ------
  virtual void request_engage(teleop::Arm arm, bool engage) = 0;
  virtual void acknowledge() = 0;
  /// Refuses a scale outside 0.05–1 (teleop.md) with a message.
  virtual Expected<bool> set_scale(double scale) = 0;
  virtual void set_absolute_orientation(bool requested) = 0;
  /// The keyboard stand-in of the foot pedals, re-sent by the GUI as a
  /// heartbeat (every 50 ms): the loop counts it only while the last one is
  /// younger than 200 ms, and only where keyboard_pedals_count() (OR-ed
  /// with the master's pedals). A stalled GUI thread releases the keys.
  virtual void set_keyboard_pedals(const teleop::Pedals& pedals) = 0;
  /// A new endoscope frame reached the surgeon's eyes (the GUI's presenter,
  /// once per new frame). Never blocks: the loop holds the instruments
  /// when these stop while video is supervised (video_lost).
  virtual void frame_presented() = 0;
  /// Something failed where nothing may (an exception caught at a GUI
  /// boundary): both arms latch internal_error until acknowledged.
  virtual void report_internal_error(const std::string& what) = 0;
  /// A judged RCM calibration for the arm (the console's calibration files):
  /// valid → its port is used (an engaged arm disengages first); not valid →
  /// the arm stays disabled and the supervisor says why.
  virtual void set_rcm_calibration(teleop::Arm arm, const teleop::RcmCalibration& calibration) = 0;
  /// A new endoscope registration (engaged arms disengage; re-anchored on engage).
  virtual void set_base_T_cam(const Eigen::Isometry3d& base_T_cam) = 0;

  // ---- what the GUI shows -------------------------------------------------------
  /// Owner's thread, ≥ 20 Hz: hands over each new event once.
  virtual void poll(const std::function<void(const teleop::Event&)>& on_event) = 0;
  [[nodiscard]] virtual const teleop::TeleopLoopThread::Telemetry& telemetry() const = 0;
  [[nodiscard]] virtual LinkStatus link_status() const = 0;
  [[nodiscard]] virtual const teleop::TeleopConfig& config() const = 0;
  /// Whether the keyboard stand-ins count at all (with a dVRK master only
  /// when the configuration's `pedals` says keyboard or both).
  [[nodiscard]] virtual bool keyboard_pedals_count() const = 0;

  // ---- a Unitree G1 through lapsurgie-g1-bridge (docs/g1.md) ------------------
  /// The bridge's newest state and when it arrived (loop clock, s); none
  /// while no bridge reports (the task-space simulator, another robot).
  [[nodiscard]] virtual std::optional<TimedBridgeState> bridge_state() const = 0;
  /// Asks the bridge to "release" the arms to the robot's own controller
  /// (which moves them: only with the instruments out of the trocars) or to
  /// "takeover" again. The bridge decides (it refuses a release while an arm follows).
  virtual void request_bridge(const std::string& request) = 0;
};

}  // namespace lapsurgie::devices
