#pragma once
// What the Robot panel shows, from the G1 bridge's newest state, without
// widgets (tests check it without pixels): the bridge's phase as a word on
// a tone, its counters, each arm's mode and why it holds, and each arm
// joint against its URDF limits (docs/g1.md). Degrees and mm only here.

#include <QColor>
#include <QLocale>
#include <QString>
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/devices/console_control.hpp"

namespace lapsurgie::ui {

/// A joint within this of a URDF limit is near it (amber) …
inline constexpr double kJointWarningDeg = 10.0;
/// … and within this, at it (red): close to where the bridge holds the arm.
inline constexpr double kJointLimitDeg = 3.0;
/// A bridge state older than this on the loop clock is "BRIDGE SILENT"
/// (the bridge publishes at 50 Hz and on every change).
inline constexpr double kBridgeSilentS = 0.5;

/// How close a joint is to the nearer of its limits.
enum class JointLevel {
  normal,   ///< more than kJointWarningDeg from both limits
  warning,  ///< within kJointWarningDeg
  limit,    ///< within kJointLimitDeg, beyond a limit, or not a number
};
JointLevel joint_level(double q_rad, double lower_rad, double upper_rad);
/// "normal", "warning", "limit" (for properties and style selectors).
QString joint_level_name(JointLevel level);
/// "" (normal), "near limit", "AT LIMIT".
QString joint_level_text(JointLevel level);
/// "left_shoulder_pitch_joint" → "shoulder pitch".
QString joint_short_name(const std::string& urdf_name);
/// The G1 arm's joints in motor order (docs/g1.md), shown before any state.
inline constexpr std::array<const char*, 7> kG1ArmJointShortNames{
    "shoulder pitch", "shoulder roll", "shoulder yaw", "elbow", "wrist roll", "wrist pitch", "wrist yaw"};

/// Colour families of the bands; colour always goes with a word.
enum class Tone {
  neutral,  ///< grey: nothing driven
  info,     ///< blue: in transition towards driving
  ok,       ///< green: driven as commanded
  caution,  ///< amber: held for an ordinary reason, or releasing
  fault,    ///< red: held by a fault, or no news from the bridge
};
QColor tone_background(Tone tone);
QColor tone_foreground(Tone tone);
/// "neutral", "info", "ok", "caution", "fault".
QString tone_name(Tone tone);

/// The panel's top: the bridge as a whole.
struct BridgeHeaderDisplay {
  bool present = false;  ///< a bridge state has arrived
  bool silent = false;   ///< … but the newest is older than kBridgeSilentS
  std::string phase;     ///< as the bridge wrote it ("active"), "" when none
  QString phase_text;    ///< "ACTIVE", "TAKING OVER 40 %", "NO ROBOT BRIDGE", "BRIDGE SILENT"
  Tone phase_tone = Tone::neutral;
  QString variant_text;          ///< "g1_29dof_rev_1_0"
  QString weight_text;           ///< "40 %"
  QString lowstate_age_text;     ///< "2.0 ms", "none yet"
  QString lowstate_counts_text;  ///< "received 1200 · rejected 2 · CRC failures 1"
  QString commands_text;         ///< rt/arm_sdk samples sent
  QString state_age_text;        ///< "20 ms", "1.25 s · last phase active"
  bool can_release = false;      ///< fresh and active
  bool can_take_over = false;    ///< fresh and released
};

struct JointDisplay {
  QString name;  ///< short: "shoulder pitch"
  bool valid = false;  ///< values present (a state has them)
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double lower_deg = kNone;
  double upper_deg = kNone;
  double measured_deg = kNone;
  double commanded_deg = kNone;
  QString value_text;  ///< measured, "12.3°", "—" when none
  JointLevel level = JointLevel::normal;  ///< of the measured q
};

struct BridgeArmDisplay {
  QString mode_text;  ///< "FOLLOWING", "HOLDING", "NO DATA"
  Tone mode_tone = Tone::neutral;
  std::string hold_cause;  ///< as the bridge wrote it
  QString cause_text;      ///< for people: "stale command"; "" while following
  QString message;         ///< the bridge's own words
  QString ik_text;         ///< "ok · 0.01 mm, 0.00°", "—" without a solve
  bool stale = false;      ///< from a silent bridge's last state
  std::vector<JointDisplay> joints;  ///< in the bridge's order (motor order)
  JointLevel worst_level = JointLevel::normal;
};

struct RobotDisplay {
  BridgeHeaderDisplay bridge;
  std::array<BridgeArmDisplay, 2> arms;  ///< by teleop::index_of(arm)
};

/// `now`: the loop clock's newest time (the telemetry's latest record t);
/// none before the first record (then the state's age is not judged).
RobotDisplay robot_display(const std::optional<devices::TimedBridgeState>& state, std::optional<double> now,
                           const QLocale& locale = QLocale());
BridgeArmDisplay bridge_arm_display(const devices::dds::BridgeArmView& arm, const QLocale& locale = QLocale());

}  // namespace lapsurgie::ui
