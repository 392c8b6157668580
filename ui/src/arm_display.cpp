// Telemetry of one arm → what its column shows (degrees and mm only here).
#include <algorithm>
#include <cmath>

#include "display_format.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/ui/arms_panel.hpp"

namespace lapsurgie::ui {

using math::deg_to_rad;
using math::rad_to_deg;

ThetaLevel theta_level(double theta_rad, double theta_max_rad, double warning_rad) {
  const double magnitude = std::abs(theta_rad);
  if (!std::isfinite(magnitude) || magnitude >= theta_max_rad - deg_to_rad(kThetaLimitMarginDeg)) {
    return ThetaLevel::limit;
  }
  return magnitude >= warning_rad ? ThetaLevel::warning : ThetaLevel::normal;
}

QString theta_level_text(ThetaLevel level) {
  switch (level) {
    case ThetaLevel::normal: return QObject::tr("normal");
    case ThetaLevel::warning: return QObject::tr("near limit");
    case ThetaLevel::limit: return QObject::tr("AT LIMIT");
  }
  return QObject::tr("AT LIMIT");
}

QString arm_state_text(teleop::ArmState state) {
  return QString::fromLatin1(teleop::to_string(state).data(),
                             static_cast<qsizetype>(teleop::to_string(state).size()))
      .toUpper();
}

// Grey, blue, green, amber, red: distinct also for the common colour-vision
// deficiencies when read together with the word.
QColor arm_state_background(teleop::ArmState state) {
  switch (state) {
    case teleop::ArmState::disabled: return QColor(0x5f, 0x63, 0x68);
    case teleop::ArmState::ready: return QColor(0x1a, 0x5f, 0xb4);
    case teleop::ArmState::engaged: return QColor(0x1e, 0x7b, 0x34);
    case teleop::ArmState::clutched: return QColor(0xf0, 0xb0, 0x00);
    case teleop::ArmState::fault: return QColor(0xc0, 0x1c, 0x28);
  }
  return QColor(0xc0, 0x1c, 0x28);
}

QColor arm_state_foreground(teleop::ArmState state) {
  return state == teleop::ArmState::clutched ? QColor(Qt::black) : QColor(Qt::white);
}

namespace {

QString orientation_text(teleop::OrientationMode mode) {
  switch (mode) {
    case teleop::OrientationMode::relative: return QObject::tr("relative");
    case teleop::OrientationMode::absolute: return QObject::tr("absolute");
    case teleop::OrientationMode::waiting_for_alignment: return QObject::tr("waiting for alignment");
  }
  return QObject::tr("relative");
}

ThetaDisplay theta_display(double theta_rad, double theta_max_rad, double warning_rad,
                           const QLocale& locale) {
  ThetaDisplay display;
  display.value_text = detail::fixed(locale, rad_to_deg(theta_rad), 1) + QStringLiteral("°");
  display.level = theta_level(theta_rad, theta_max_rad, warning_rad);
  display.level_text = theta_level_text(display.level);
  return display;
}

}  // namespace

ArmDisplay arm_display(const teleop::ArmTelemetry& arm, double theta_max_rad, double warning_rad,
                       const QLocale& locale) {
  ArmDisplay display;
  display.state = arm.state;
  display.state_text = arm_state_text(arm.state);
  display.state_background = arm_state_background(arm.state);
  display.state_foreground = arm_state_foreground(arm.state);
  if (arm.published) {
    display.theta1 = theta_display(arm.theta1, theta_max_rad, warning_rad, locale);
    display.theta2 = theta_display(arm.theta2, theta_max_rad, warning_rad, locale);
    display.theta_level = std::max(display.theta1.level, display.theta2.level);
    display.insertion_text = detail::fixed(locale, arm.insertion * 1000.0, 1) + QStringLiteral(" mm");
  } else {
    // Nothing commanded this cycle: the telemetry's zeros are not angles.
    display.theta1 = ThetaDisplay{detail::kNoValue, ThetaLevel::normal, theta_level_text(ThetaLevel::normal)};
    display.theta2 = display.theta1;
    display.theta_level = ThetaLevel::normal;
    display.insertion_text = detail::kNoValue;
  }
  const std::string_view status = kinematics::to_string(arm.inverse_status);
  display.inverse_text = arm.inverse_ran
                             ? QString::fromLatin1(status.data(), static_cast<qsizetype>(status.size()))
                             : detail::kNoValue;
  display.tracking_text =
      arm.tracking_valid
          ? QStringLiteral("%1 mm, %2°")
                .arg(detail::fixed(locale, arm.tracking_position_error * 1000.0, 2),
                     detail::fixed(locale, rad_to_deg(arm.tracking_orientation_error), 1))
          : detail::kNoValue;
  display.jaw_text = detail::fixed(locale, rad_to_deg(arm.jaw), 1) + QStringLiteral("°");
  display.orientation_text = orientation_text(arm.orientation_mode);
  return display;
}

}  // namespace lapsurgie::ui
