// The G1 bridge's state → what the Robot panel shows. The phase and hold
// cause words are the bridge's own (core's robot::to_string), so a name
// changed there is noticed here as "unknown" rather than shown as healthy.
#include "lapsurgie/ui/robot_display.hpp"

#include <QObject>
#include <algorithm>
#include <cmath>

#include "display_format.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/robot/g1_bridge_types.hpp"

namespace lapsurgie::ui {

using math::deg_to_rad;
using math::rad_to_deg;

namespace {

QString from_std(const std::string& text) { return QString::fromStdString(text); }

constexpr std::array<robot::BridgePhase, 5> kPhases{
    robot::BridgePhase::waiting_for_robot, robot::BridgePhase::taking_over, robot::BridgePhase::active,
    robot::BridgePhase::releasing, robot::BridgePhase::released};

std::optional<robot::BridgePhase> phase_from(const std::string& text) {
  for (robot::BridgePhase phase : kPhases) {
    if (text == robot::to_string(phase)) return phase;
  }
  return std::nullopt;
}

std::optional<robot::HoldCause> cause_from(const std::string& text) {
  for (std::size_t i = 0; i < robot::kHoldCauseCount; ++i) {
    const auto cause = static_cast<robot::HoldCause>(i);
    if (text == robot::to_string(cause)) return cause;
  }
  return std::nullopt;
}

QString cause_words(robot::HoldCause cause) {
  switch (cause) {
    case robot::HoldCause::none: return QString();
    case robot::HoldCause::not_active: return QObject::tr("not taken over");
    case robot::HoldCause::no_command: return QObject::tr("no command yet");
    case robot::HoldCause::stale_command: return QObject::tr("stale command");
    case robot::HoldCause::invalid_command: return QObject::tr("invalid command");
    case robot::HoldCause::target_jump: return QObject::tr("target jump");
    case robot::HoldCause::ik_limited: return QObject::tr("IK limited");
    case robot::HoldCause::ik_unreachable: return QObject::tr("IK unreachable");
    case robot::HoldCause::joint_at_limit: return QObject::tr("joint at limit");
    case robot::HoldCause::lowstate_stale: return QObject::tr("rt/lowstate stale");
    case robot::HoldCause::lowstate_invalid: return QObject::tr("rt/lowstate invalid");
  }
  return QObject::tr("unknown cause");
}

QString percent(double weight) {
  const double clamped = std::isfinite(weight) ? std::clamp(weight, 0.0, 1.0) : 0.0;
  return QString::number(std::lround(clamped * 100.0)) + QStringLiteral(" %");
}

QString milliseconds(const QLocale& locale, double seconds) {
  return detail::fixed(locale, seconds * 1000.0, 1) + QStringLiteral(" ms");
}

QString age_text(const QLocale& locale, double seconds) {
  return seconds < 1.0 ? detail::fixed(locale, seconds * 1000.0, 0) + QStringLiteral(" ms")
                       : detail::fixed(locale, seconds, 2) + QStringLiteral(" s");
}

void phase_words(BridgeHeaderDisplay& header, double weight) {
  const std::optional<robot::BridgePhase> phase = phase_from(header.phase);
  if (!phase) {
    header.phase_text = QObject::tr("UNKNOWN PHASE \"%1\"").arg(from_std(header.phase));
    header.phase_tone = Tone::fault;
    return;
  }
  switch (*phase) {
    case robot::BridgePhase::waiting_for_robot:
      header.phase_text = QObject::tr("WAITING FOR ROBOT");
      header.phase_tone = Tone::neutral;
      return;
    case robot::BridgePhase::taking_over:
      header.phase_text = QObject::tr("TAKING OVER %1").arg(percent(weight));
      header.phase_tone = Tone::info;
      return;
    case robot::BridgePhase::active:
      header.phase_text = QObject::tr("ACTIVE");
      header.phase_tone = Tone::ok;
      return;
    case robot::BridgePhase::releasing:
      header.phase_text = QObject::tr("RELEASING %1").arg(percent(weight));
      header.phase_tone = Tone::caution;
      return;
    case robot::BridgePhase::released:
      header.phase_text = QObject::tr("RELEASED");
      header.phase_tone = Tone::neutral;
      return;
  }
}

BridgeArmDisplay no_arm_data() {
  BridgeArmDisplay display;
  display.mode_text = QObject::tr("NO DATA");
  display.mode_tone = Tone::neutral;
  display.ik_text = detail::kNoValue;
  for (const char* name : kG1ArmJointShortNames) {
    JointDisplay joint;
    joint.name = QString::fromLatin1(name);
    joint.value_text = detail::kNoValue;
    display.joints.push_back(joint);
  }
  return display;
}

}  // namespace

JointLevel joint_level(double q_rad, double lower_rad, double upper_rad) {
  if (!std::isfinite(q_rad) || !std::isfinite(lower_rad) || !std::isfinite(upper_rad) || lower_rad >= upper_rad) {
    return JointLevel::limit;
  }
  const double margin = std::min(q_rad - lower_rad, upper_rad - q_rad);  // < 0: beyond a limit
  if (margin <= deg_to_rad(kJointLimitDeg)) return JointLevel::limit;
  return margin <= deg_to_rad(kJointWarningDeg) ? JointLevel::warning : JointLevel::normal;
}

QString joint_level_name(JointLevel level) {
  switch (level) {
    case JointLevel::normal: return QStringLiteral("normal");
    case JointLevel::warning: return QStringLiteral("warning");
    case JointLevel::limit: return QStringLiteral("limit");
  }
  return QStringLiteral("limit");
}

QString joint_level_text(JointLevel level) {
  switch (level) {
    case JointLevel::normal: return QString();
    case JointLevel::warning: return QObject::tr("near limit");
    case JointLevel::limit: return QObject::tr("AT LIMIT");
  }
  return QObject::tr("AT LIMIT");
}

QString joint_short_name(const std::string& urdf_name) {
  QString name = from_std(urdf_name);
  for (const QString& side : {QStringLiteral("left_"), QStringLiteral("right_")}) {
    if (name.startsWith(side)) name.remove(0, side.size());
  }
  if (name.endsWith(QLatin1String("_joint"))) name.chop(6);
  return name.replace(QLatin1Char('_'), QLatin1Char(' '));
}

// Grey, blue, green, amber, red as on the Arms panel's state bands.
QColor tone_background(Tone tone) {
  switch (tone) {
    case Tone::neutral: return QColor(0x5f, 0x63, 0x68);
    case Tone::info: return QColor(0x1a, 0x5f, 0xb4);
    case Tone::ok: return QColor(0x1e, 0x7b, 0x34);
    case Tone::caution: return QColor(0xf0, 0xb0, 0x00);
    case Tone::fault: return QColor(0xc0, 0x1c, 0x28);
  }
  return QColor(0xc0, 0x1c, 0x28);
}

QColor tone_foreground(Tone tone) { return tone == Tone::caution ? QColor(Qt::black) : QColor(Qt::white); }

QString tone_name(Tone tone) {
  switch (tone) {
    case Tone::neutral: return QStringLiteral("neutral");
    case Tone::info: return QStringLiteral("info");
    case Tone::ok: return QStringLiteral("ok");
    case Tone::caution: return QStringLiteral("caution");
    case Tone::fault: return QStringLiteral("fault");
  }
  return QStringLiteral("fault");
}

BridgeArmDisplay bridge_arm_display(const devices::dds::BridgeArmView& arm, const QLocale& locale) {
  BridgeArmDisplay display;
  display.hold_cause = arm.hold_cause;
  display.message = from_std(arm.message);
  const std::optional<robot::HoldCause> cause = cause_from(arm.hold_cause);
  display.cause_text = cause ? cause_words(*cause) : QObject::tr("unknown cause \"%1\"").arg(from_std(arm.hold_cause));
  if (arm.mode == "following") {
    display.mode_text = QObject::tr("FOLLOWING");
    display.mode_tone = Tone::ok;
  } else if (arm.mode == "holding") {
    display.mode_text = QObject::tr("HOLDING");
    // An unknown cause is treated as a fault: never shown milder than it may be.
    display.mode_tone = cause && !robot::is_fault(*cause) ? Tone::caution : Tone::fault;
  } else {
    display.mode_text = QObject::tr("UNKNOWN MODE \"%1\"").arg(from_std(arm.mode));
    display.mode_tone = Tone::fault;
  }
  if (arm.ik_status.empty()) {
    display.ik_text = detail::kNoValue;
  } else {
    display.ik_text = QStringLiteral("%1 · %2 mm, %3°")
                          .arg(from_std(arm.ik_status), detail::fixed(locale, arm.position_error * 1000.0, 2),
                               detail::fixed(locale, rad_to_deg(arm.rotation_error), 2));
    if (arm.speed_limited) display.ik_text += QObject::tr(" · speed limited");
  }
  // The edge checks the lengths agree; the shortest is used all the same.
  const std::size_t n = std::min({arm.joint_names.size(), arm.q_measured.size(), arm.q_commanded.size(),
                                  arm.lower.size(), arm.upper.size()});
  for (std::size_t i = 0; i < n; ++i) {
    JointDisplay joint;
    joint.name = joint_short_name(arm.joint_names[i]);
    joint.valid = true;
    joint.lower_deg = rad_to_deg(arm.lower[i]);
    joint.upper_deg = rad_to_deg(arm.upper[i]);
    joint.measured_deg = rad_to_deg(arm.q_measured[i]);
    joint.commanded_deg = rad_to_deg(arm.q_commanded[i]);
    joint.value_text = detail::fixed(locale, joint.measured_deg, 1) + QStringLiteral("°");
    joint.level = joint_level(arm.q_measured[i], arm.lower[i], arm.upper[i]);
    display.worst_level = std::max(display.worst_level, joint.level);
    display.joints.push_back(joint);
  }
  if (display.joints.empty()) display.joints = no_arm_data().joints;
  return display;
}

RobotDisplay robot_display(const std::optional<devices::TimedBridgeState>& state, std::optional<double> now,
                           const QLocale& locale) {
  RobotDisplay display;
  BridgeHeaderDisplay& header = display.bridge;
  header.variant_text = header.weight_text = header.lowstate_age_text = header.lowstate_counts_text =
      header.commands_text = header.state_age_text = detail::kNoValue;
  if (!state) {
    header.phase_text = QObject::tr("NO ROBOT BRIDGE");
    header.phase_tone = Tone::neutral;
    display.arms = {no_arm_data(), no_arm_data()};
    return display;
  }
  const devices::dds::BridgeStateView& s = state->state;
  header.present = true;
  header.phase = s.phase;
  // A state that arrived after the newest record is as fresh as can be told.
  const bool age_known = now.has_value();
  const double age = age_known ? std::max(0.0, now.value_or(0.0) - state->received) : 0.0;
  header.silent = age_known && age > kBridgeSilentS;
  header.variant_text = s.robot_variant.empty() ? detail::kNoValue : from_std(s.robot_variant);
  header.weight_text = percent(s.weight);
  header.lowstate_age_text = s.lowstate_age < 0.0 ? QObject::tr("none yet") : milliseconds(locale, s.lowstate_age);
  header.lowstate_counts_text = QObject::tr("received %1 · rejected %2 · CRC failures %3")
                                    .arg(s.lowstate_received)
                                    .arg(s.lowstate_rejected)
                                    .arg(s.lowstate_crc_failures);
  header.commands_text = QString::number(s.commands);
  if (age_known) header.state_age_text = age_text(locale, age);
  phase_words(header, s.weight);
  for (std::size_t i = 0; i < display.arms.size(); ++i) display.arms[i] = bridge_arm_display(s.arms[i], locale);
  if (header.silent) {
    // What it said last is kept for reading, never shown as current.
    header.state_age_text += QObject::tr(" · last phase %1").arg(from_std(s.phase));
    header.phase_text = QObject::tr("BRIDGE SILENT");
    header.phase_tone = Tone::fault;
    for (BridgeArmDisplay& arm : display.arms) {
      arm.mode_text = QObject::tr("NO DATA");
      arm.mode_tone = Tone::neutral;
      arm.cause_text = QObject::tr("bridge silent");
      arm.stale = true;
    }
    return display;
  }
  const std::optional<robot::BridgePhase> phase = phase_from(s.phase);
  header.can_release = phase == robot::BridgePhase::active;
  header.can_take_over = phase == robot::BridgePhase::released;
  return display;
}

}  // namespace lapsurgie::ui
