#pragma once
// The safety supervisor of teleop.md: the per-arm state machine
//
//   disabled ──(robot link up ∧ robot enabled ∧ calibration valid)──▶ ready
//   ready ──(operator present ∧ master fresh ∧ engage requested)──▶ engaged
//   engaged ◀──clutch──▶ clutched
//   any ──(latched fault)──▶ fault ──(every cause cleared ∧ acknowledge)──▶ ready
//   engaged/clutched ──(operator absent, master stale, disengage request)──▶ ready
//   any but fault ──(robot FAULT/DISABLED, calibration invalid)──▶ disabled
//
// and the fault table (fault_table.hpp). It is the only place that decides
// whether a command is published. Deterministic: no clock, no threads; every
// call takes the loop time t in seconds. Not thread-safe (the loop owns it).
//
// One cycle:
//   sup.set_pedals(p); sup.note_measured_state(arm, t_meas); ...   inputs (levels)
//   sup.request_engage(arm, on); sup.acknowledge();                 operator actions (events)
//   sup.check_master_sample(arm, sample, t);                        for each new sample
//   CycleEdges edges = sup.update(t);                               transitions
//   if (edges.arm(a).needs_reanchor()) mapping.reanchor(...);        the caller re-anchors
//   ... mapping → speed limiter → inverse map ...
//   PublishDecision d = sup.decide(a, inverse_result, clamped, t);  publish d.base_T_ee or not
//   for (Event& e : sup.drain_events()) ...

#include <Eigen/Geometry>
#include <array>
#include <bitset>
#include <cstdint>
#include <utility>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/teleop/config.hpp"
#include "lapsurgie/teleop/fault_table.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::teleop {

/// The robot's own operating state, as it reports it (one robot for both arms).
enum class RobotOperatingState { enabled, disabled, fault };
constexpr std::string_view to_string(RobotOperatingState state) {
  switch (state) {
    case RobotOperatingState::enabled: return "ENABLED";
    case RobotOperatingState::disabled: return "DISABLED";
    case RobotOperatingState::fault: return "FAULT";
  }
  return "FAULT";
}

/// Names of the events that are state transitions rather than rows of the fault table.
namespace transition_events {
inline constexpr std::string_view arm_ready = "arm_ready";                   ///< disabled → ready
inline constexpr std::string_view engaged = "engaged";                       ///< ready → engaged (re-anchor)
inline constexpr std::string_view clutch_pressed = "clutch_pressed";         ///< engaged → clutched
inline constexpr std::string_view clutch_released = "clutch_released";       ///< clutched → engaged (re-anchor)
inline constexpr std::string_view clutch_tapped = "clutch_tapped";           ///< a quick tap while engaged (re-anchor)
inline constexpr std::string_view disengaged = "disengaged";                 ///< operator's disengage request
inline constexpr std::string_view operator_left = "operator_left";           ///< operator no longer present
inline constexpr std::string_view calibration_invalid = "calibration_invalid";  ///< → disabled
inline constexpr std::string_view engage_waiting = "engage_waiting";         ///< request pending: why
inline constexpr std::string_view engage_refused = "engage_refused";         ///< request dropped (fault)
inline constexpr std::string_view fault_cause_cleared = "fault_cause_cleared";  ///< acknowledge now possible
inline constexpr std::string_view fault_acknowledged = "fault_acknowledged";    ///< fault → ready/disabled
inline constexpr std::string_view acknowledge_refused = "acknowledge_refused";  ///< a cause persists
inline constexpr std::string_view engage_expired = "engage_expired";  ///< a pending request timed out
/// The calibration expired while engaged: kept engaged, the next engage is refused.
inline constexpr std::string_view calibration_expired = "calibration_expired";
}  // namespace transition_events

enum class SampleRejection {
  none,                  ///< accepted
  invalid,               ///< non-finite pose, gripper or time, or non-unit rotation (fault)
  gripper_out_of_range,  ///< fault
  jump,                  ///< position step above the limit (fault)
  stale,                 ///< older than the staleness limit at t (disengage, not a fault)
  out_of_order,          ///< not newer than the previous sample: ignored (no fault, no event)
  repeated_stamp,        ///< the same header stamp as the previous sample: ignored, not fresh
};
std::string_view to_string(SampleRejection reason);

struct SampleCheck {
  bool accepted = false;
  SampleRejection reason = SampleRejection::none;
  EventText message;  ///< empty when accepted
};

/// Per-arm edges of one update(); the caller re-anchors the mapping on them.
struct ArmEdges {
  bool entered_engaged = false;  ///< ready → engaged: anchor
  bool clutch_pressed = false;   ///< engaged → clutched: freeze the target
  bool clutch_released = false;  ///< clutched → engaged: anchor
  bool disengaged = false;       ///< left engaged/clutched for any reason
  [[nodiscard]] bool needs_reanchor() const { return entered_engaged || clutch_released; }
};
struct CycleEdges {
  std::array<ArmEdges, 2> arms;
  [[nodiscard]] const ArmEdges& arm(Arm a) const { return arms[index_of(a)]; }
};

/// Whether to send a command this cycle, and which one.
struct PublishDecision {
  bool publish = false;
  /// True: this cycle's validated inverse solution; false: a re-publish of the
  /// last good command (hold). Meaningless when publish is false.
  bool fresh = false;
  /// Valid when publish: a finite, orthonormal pose that passed validation.
  Eigen::Isometry3d base_T_ee = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d base_T_h1 = Eigen::Isometry3d::Identity();
  double theta1 = 0.0;  ///< rad, of the published command
  double theta2 = 0.0;  ///< rad
  kinematics::Status inverse_status = kinematics::Status::invalid;  ///< of this cycle's solve
  /// The master's gripper is stale or missing: the jaw keeps its last command.
  bool hold_jaw = false;
  /// The last stage clamped base_T_ee towards the previous published pose.
  bool step_clamped = false;
};

struct ConsoleState {
  ArmState worst = ArmState::disabled;  ///< fault > disabled > ready > clutched > engaged
  std::array<ArmState, 2> arms{ArmState::disabled, ArmState::disabled};
  bool operator_present = false;
  bool clutch = false;
  RobotOperatingState robot = RobotOperatingState::disabled;
  bool any_fault_latched = false;
};

class Supervisor {
 public:
  /// Starts with both arms disabled, no robot link, the robot DISABLED and
  /// calibration invalid: the caller reports each before anything engages.
  explicit Supervisor(LimitsConfig limits = {});

  // ---- inputs (levels; take effect in update) -------------------------------
  void set_pedals(const Pedals& pedals);
  /// Time (loop clock) of the last measured robot state received for the
  /// arm, with its measured wrist pose when the robot reports one (validated
  /// by the caller). The pose is checked against the commands: on engage and
  /// while engaged (tracking_error).
  void note_measured_state(Arm arm, double measured_t,
                           const std::optional<Eigen::Isometry3d>& base_T_ee = std::nullopt);
  /// The transport reports the link lost at `t` (a missed DDS deadline): the
  /// link counts as down until a measured state newer than `t` arrives.
  void note_link_lost(Arm arm, double t);
  void set_robot_operating_state(RobotOperatingState state);
  /// CRTK is_homed / is_busy of the robot: not homed or busy is not READY.
  void set_robot_readiness(bool is_homed, bool is_busy);
  void set_calibration_valid(Arm arm, bool valid);
  /// The arm's RCM calibration and, when it is not valid, why (for people:
  /// "no RCM calibration: …/rcm.json is missing"). An invalid calibration
  /// disables the arm; "why not engaging" and the refusal events say why.
  /// `expired`: not valid only by age. An engaged arm stays engaged (a
  /// warning event); the next engage is refused.
  void set_calibration(Arm arm, bool valid, std::string_view reason, bool expired = false);
  /// Why the measured wrist pose cannot be engaged from on a first engage
  /// (the caller's kinematic check against the port; empty: fine). Call
  /// when it changes.
  void set_engage_geometry_problem(Arm arm, std::string_view problem);
  /// Video supervision: while an arm is engaged, no frame presented for
  /// `hold_after` s latches video_lost. nullopt: off (the console says so).
  void set_video_supervision(std::optional<double> hold_after);
  /// A new endoscope frame reached the surgeon at loop time t.
  void note_frame_presented(double t);
  /// An exception or failure outside the cycle's own checks: both arms latch
  /// internal_error (cleared at once: acknowledge resumes).
  void report_internal_error(std::string_view what, double t);
  /// A second writer appeared on one of `arm`'s master topics (both arms:
  /// nullopt, a pedal): master_second_writer latches, cleared at once (its
  /// samples are dropped at the edge; acknowledge resumes).
  void report_master_second_writer(std::optional<Arm> arm, std::string_view what, double t);

  // ---- operator actions (events; take effect in the next update) ------------
  /// Call when the operator asks, not every cycle: true requests engage (kept
  /// pending in ready/disabled until the conditions hold; dropped with an
  /// event in fault); false withdraws it and disengages. Any disengage the
  /// supervisor makes itself consumes the request.
  void request_engage(Arm arm, bool engage);
  /// Acknowledge latched faults of both arms (processed in update, after the
  /// robot link check and before every other transition).
  void acknowledge();

  // ---- the cycle ------------------------------------------------------------
  /// Validation at the edge. A rejected sample is never used; the latched
  /// reasons fault the arm at once, stale disengages it.
  SampleCheck check_master_sample(Arm arm, const MasterSample& sample, double t);
  /// Applies acknowledge, inputs and timeouts; returns the edges of this cycle.
  CycleEdges update(double t);
  /// After the inverse mapping of this cycle's (speed-limited) target. Its
  /// last stage clamps the step from the previous published wrist pose
  /// (wrist_step_speed, wrist_step_angular_speed) whatever came before.
  PublishDecision decide(Arm arm, const kinematics::InverseResult& inverse, bool speed_clamped,
                         double t);

  // ---- outputs --------------------------------------------------------------
  [[nodiscard]] ArmState state(Arm arm) const { return arms_[index_of(arm)].state; }
  [[nodiscard]] ConsoleState console_state() const;
  [[nodiscard]] bool master_fresh(Arm arm, double t) const;
  [[nodiscard]] bool robot_link_up(Arm arm, double t) const;
  /// Whether the video supervision is on, and whether a frame is recent.
  [[nodiscard]] bool video_supervised() const { return video_hold_after_.has_value(); }
  [[nodiscard]] bool video_fresh(double t) const;
  /// s since the newest accepted master sample / measured robot state (none yet: nullopt).
  [[nodiscard]] std::optional<double> master_sample_age(Arm arm, double t) const;
  [[nodiscard]] std::optional<double> measured_state_age(Arm arm, double t) const;
  /// Causes latched and not yet acknowledged, and whether each has cleared.
  [[nodiscard]] std::vector<FaultCause> latched_faults(Arm arm) const;
  [[nodiscard]] std::vector<FaultCause> active_latched_faults(Arm arm) const;
  [[nodiscard]] const std::optional<PublishDecision>& last_good_command(Arm arm) const {
    return arms_[index_of(arm)].last_good;
  }
  /// Events since the last drain, in order.
  std::vector<Event> drain_events();
  /// The same into `out` (cleared first): with out's capacity at least
  /// kMaxEventsPerCycle, nothing is allocated (the loop's way).
  void drain_events_into(std::vector<Event>& out);
  /// At most this many events are kept between drains; more are dropped, counted.
  static constexpr std::size_t kMaxEventsPerCycle = 64;
  [[nodiscard]] std::uint64_t dropped_events() const { return dropped_events_; }
  [[nodiscard]] const LimitsConfig& limits() const { return limits_; }

 private:
  struct ReportedSample {
    double t = 0.0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
  };
  struct RateLimitedReport {
    bool ongoing = false;
    double last_reported_t = 0.0;
    long suppressed = 0;
  };
  struct ArmSupervision {
    ArmState state = ArmState::disabled;
    std::optional<ReportedSample> last_accepted;    ///< freshness and the mapping's input
    std::optional<ReportedSample> last_consistent;  ///< jump reference (valid, in order)
    bool stale_reported = false;                    ///< inside a stale episode
    std::optional<double> last_measured_t;
    std::optional<Eigen::Isometry3d> measured_base_T_ee;
    /// The last command published while the robot link has been up: a
    /// robot that is not there has moved (checked on engage). Forgotten when
    /// the link goes down (a new robot session: the first-engage rules).
    std::optional<Eigen::Isometry3d> last_commanded_base_T_ee;
    /// The previous published wrist pose and when: the final step limit.
    std::optional<std::pair<double, Eigen::Isometry3d>> last_published;
    std::optional<double> tracking_exceeded_since;
    std::optional<std::int64_t> last_stamp_ns;
    bool gripper_fresh = true;
    std::optional<double> gripper_t;
    std::optional<double> engage_requested_at;
    bool calibration_expired = false;
    bool calibration_expiry_warned = false;
    EventText engage_geometry_problem;
    std::optional<double> link_lost_at;  ///< reported by the transport
    bool link_was_up = false;
    bool calibration_valid = false;
    EventText calibration_reason = "calibration invalid";  ///< when not valid
    bool engage_requested = false;
    bool engage_request_new = false;
    std::bitset<kFaultCauseCount> latched;  ///< awaiting acknowledge
    std::bitset<kFaultCauseCount> active;   ///< latched and the cause persists
    std::array<RateLimitedReport, kFaultCauseCount> reports{};
    std::optional<PublishDecision> last_good;
    ArmEdges pending_edges;  ///< since the last update
  };

  ArmSupervision& arm_data(Arm arm) { return arms_[index_of(arm)]; }
  // Not "emit": Qt defines that word as a macro and the GUI includes this header.
  void push_event(const Event& event);
  void emit_transition(std::string_view name, std::optional<Arm> arm, const EventText& message,
                       double t);
  static EventText fault_message_or_plain(Arm arm, std::optional<FaultCause> cause,
                                          std::string_view details);
  void latch_fault(Arm arm, FaultCause cause, std::string_view details, double t);
  void clear_cause(Arm arm, FaultCause cause, double t);
  /// Moves the arm to `next`, consuming the engage request; from engaged or
  /// clutched it also drops the last good command and records a disengage edge.
  void leave_engagement(Arm arm, ArmState next);
  void report_rate_limited(Arm arm, FaultCause cause, std::string_view details, double t);
  void end_rate_limited(Arm arm, FaultCause cause);
  void report_stale(Arm arm, std::string_view details, double t);
  [[nodiscard]] bool ready_conditions_hold(Arm arm, double t) const;
  /// Empty when the measured wrist may be engaged from; else why not.
  [[nodiscard]] EventText engage_pose_problem(Arm arm) const;
  [[nodiscard]] bool engage_conditions_hold(Arm arm, double t) const;
  void check_video(Arm arm, double t);
  void check_tracking(Arm arm, double t);
  /// Engaged: whether the gripper is fresh (else reported, the jaw holds).
  bool check_gripper(Arm arm, double t);
  /// A header stamp from the future (beyond master_stamp_future): why.
  [[nodiscard]] std::optional<EventText> stamp_problem(const MasterSample& sample) const;
  /// The last stage: clamps `decision` towards the previous published pose.
  void limit_step(Arm arm, PublishDecision& decision, double t);
  [[nodiscard]] EventText why_not_engaging(Arm arm, double t) const;
  void process_acknowledge(Arm arm, double t);
  void update_arm(Arm arm, double t);

  LimitsConfig limits_;
  Pedals pedals_;
  bool clutch_tapped_ = false;  ///< a new quick tap since the last update()
  RobotOperatingState robot_ = RobotOperatingState::disabled;
  bool robot_homed_ = true;
  bool robot_busy_ = false;
  std::optional<double> video_hold_after_;
  std::optional<double> last_frame_t_;
  bool acknowledge_pending_ = false;
  std::array<ArmSupervision, 2> arms_;
  std::vector<Event> events_;  ///< reserved to kMaxEventsPerCycle
  std::uint64_t dropped_events_ = 0;
};

}  // namespace lapsurgie::teleop
