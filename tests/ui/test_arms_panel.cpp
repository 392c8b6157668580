// The Arms panel fed like the console feeds it: records in the loop's real
// ring (RecordingControl) handed over by SessionPump::pumpOnce(), checked on
// what each arm's column shows.
#include <QDir>
#include <QSet>
#include <QtTest>
#include <array>
#include <cmath>
#include <utility>

#include "gui_test_registry.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/arms_panel.hpp"
#include "lapsurgie/ui/session_pump.hpp"
#include "recording_control.hpp"

namespace {

using lapsurgie::math::deg_to_rad;
using lapsurgie::teleop::Arm;
using lapsurgie::teleop::ArmState;
using lapsurgie::teleop::TelemetryRecord;
using lapsurgie::ui::ThetaLevel;

constexpr double kWarningBandDeg = 40.0;

// The console's wiring: a session's control, its pump and the panel.
struct Rig {
  lapsurgie::gui_test::RecordingControl control{lapsurgie::teleop::default_config()};
  lapsurgie::ui::SessionPump pump{control};
  lapsurgie::ui::ArmsPanel panel{control.config(), kWarningBandDeg};
  double t = 0.0;

  Rig() {
    QObject::connect(&pump, &lapsurgie::ui::SessionPump::telemetryArrived, &panel,
                     &lapsurgie::ui::ArmsPanel::showTelemetry);
  }
  /// One record with the left arm as given (right arm ready, θ = 0) and a tick.
  void show_left(ArmState state, double theta1_deg, double theta2_deg = 0.0) {
    TelemetryRecord record;
    t += 0.002;
    record.t = t;
    auto& left = record.arms[lapsurgie::teleop::index_of(Arm::left)];
    left.state = state;
    left.published = true;
    left.theta1 = deg_to_rad(theta1_deg);
    left.theta2 = deg_to_rad(theta2_deg);
    record.arms[lapsurgie::teleop::index_of(Arm::right)].state = ArmState::ready;
    control.push(record);
    pump.pumpOnce();
  }
  [[nodiscard]] lapsurgie::ui::ArmColumn& left() const { return *panel.column(Arm::left); }
};

}  // namespace

class ArmsPanelTest : public QObject {
  Q_OBJECT

 private slots:
  void theta_levels_follow_the_band_and_the_limit() {
    const double theta_max = deg_to_rad(45.0);
    const double band = deg_to_rad(kWarningBandDeg);
    QCOMPARE(lapsurgie::ui::theta_level(deg_to_rad(39.9), theta_max, band), ThetaLevel::normal);
    QCOMPARE(lapsurgie::ui::theta_level(deg_to_rad(40.0), theta_max, band), ThetaLevel::warning);
    QCOMPARE(lapsurgie::ui::theta_level(deg_to_rad(-44.9), theta_max, band), ThetaLevel::warning);
    QCOMPARE(lapsurgie::ui::theta_level(deg_to_rad(44.96), theta_max, band), ThetaLevel::limit);
    QCOMPARE(lapsurgie::ui::theta_level(deg_to_rad(-45.0), theta_max, band), ThetaLevel::limit);
    QCOMPARE(lapsurgie::ui::theta_level(std::nan(""), theta_max, band), ThetaLevel::limit);
  }

  void display_shows_units_and_dashes() {
    lapsurgie::teleop::ArmTelemetry arm;
    arm.state = ArmState::engaged;
    arm.published = true;
    arm.theta1 = deg_to_rad(12.34);
    arm.theta2 = deg_to_rad(-41.0);
    arm.insertion = 0.1234;
    arm.jaw = deg_to_rad(30.0);
    const QLocale c_locale = QLocale::c();
    auto display = lapsurgie::ui::arm_display(arm, deg_to_rad(45.0), deg_to_rad(kWarningBandDeg), c_locale);
    QCOMPARE(display.state_text, QStringLiteral("ENGAGED"));
    QCOMPARE(display.theta1.value_text, QStringLiteral("12.3°"));
    QCOMPARE(display.theta2.value_text, QStringLiteral("-41.0°"));
    QCOMPARE(display.theta_level, ThetaLevel::warning);  // the worse of the two
    QCOMPARE(display.insertion_text, QStringLiteral("123.4 mm"));
    QCOMPARE(display.jaw_text, QStringLiteral("30.0°"));
    QCOMPARE(display.inverse_text, QStringLiteral("—"));   // no inverse ran
    QCOMPARE(display.tracking_text, QStringLiteral("—"));  // no tracking yet
    QCOMPARE(display.orientation_text, QStringLiteral("relative"));

    arm.inverse_ran = true;
    arm.inverse_status = lapsurgie::kinematics::Status::limited;
    arm.tracking_valid = true;
    arm.tracking_position_error = 0.0015;
    arm.tracking_orientation_error = deg_to_rad(2.0);
    arm.orientation_mode = lapsurgie::teleop::OrientationMode::waiting_for_alignment;
    display = lapsurgie::ui::arm_display(arm, deg_to_rad(45.0), deg_to_rad(kWarningBandDeg), c_locale);
    QCOMPARE(display.inverse_text, QStringLiteral("limited"));
    QCOMPARE(display.tracking_text, QStringLiteral("1.50 mm, 2.0°"));
    QCOMPARE(display.orientation_text, QStringLiteral("waiting for alignment"));

    arm.published = false;  // nothing commanded (ready, held): no angles to show
    display = lapsurgie::ui::arm_display(arm, deg_to_rad(45.0), deg_to_rad(kWarningBandDeg), c_locale);
    QCOMPARE(display.theta1.value_text, QStringLiteral("—"));
    QCOMPARE(display.theta2.value_text, QStringLiteral("—"));
    QCOMPARE(display.theta_level, ThetaLevel::normal);
    QCOMPARE(display.insertion_text, QStringLiteral("—"));
  }

  void theta_crossing_band_then_limit_changes_the_level() {
    Rig rig;
    rig.show_left(ArmState::engaged, 10.0);
    QTRY_COMPARE(rig.left().thetaLevel(), ThetaLevel::normal);
    QVERIFY2(rig.left().thetaText(1).contains(QStringLiteral("normal")), qPrintable(rig.left().thetaText(1)));

    rig.show_left(ArmState::engaged, 10.0, -41.5);  // θ2 into the warning band
    QTRY_COMPARE(rig.left().thetaLevel(), ThetaLevel::warning);
    QVERIFY2(rig.left().thetaText(2).contains(QStringLiteral("near limit")), qPrintable(rig.left().thetaText(2)));
    QVERIFY(rig.left().thetaText(1).contains(QStringLiteral("normal")));
    QCOMPARE(rig.left().property("thetaLevel").value<ThetaLevel>(), ThetaLevel::warning);
    QCOMPARE(rig.left().property("thetaLevelName").toString(), QStringLiteral("warning"));

    rig.show_left(ArmState::engaged, 45.0, -41.5);  // θ1 at θmax
    QTRY_COMPARE(rig.left().thetaLevel(), ThetaLevel::limit);
    QVERIFY2(rig.left().thetaText(1).contains(QStringLiteral("AT LIMIT")), qPrintable(rig.left().thetaText(1)));
    QCOMPARE(rig.panel.column(Arm::right)->thetaLevel(), ThetaLevel::normal);  // the other arm is unaffected

    rig.panel.setWarningBand(30.0);  // the band is a preference, applied at once
    rig.show_left(ArmState::engaged, 35.0);
    QTRY_COMPARE(rig.left().thetaLevel(), ThetaLevel::warning);

    rig.panel.resize(700, 420);
    rig.panel.show();
    QVERIFY(rig.panel.grab().save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath("arms_panel.png")));
  }

  void state_shows_its_word_and_its_own_colour() {
    Rig rig;
    QSet<QRgb> colours;
    const std::array<std::pair<ArmState, QString>, 5> states{{{ArmState::disabled, "DISABLED"},
                                                               {ArmState::ready, "READY"},
                                                               {ArmState::engaged, "ENGAGED"},
                                                               {ArmState::clutched, "CLUTCHED"},
                                                               {ArmState::fault, "FAULT"}}};
    for (const auto& [state, word] : states) {
      rig.show_left(state, 0.0);
      QTRY_COMPARE(rig.left().stateText(), word);
      QCOMPARE(rig.left().property("stateText").toString(), word);
      QCOMPARE(rig.left().stateColor(), lapsurgie::ui::arm_state_background(state));
      colours.insert(rig.left().stateColor().rgb());
      QCOMPARE(rig.panel.column(Arm::right)->stateText(), QStringLiteral("READY"));
    }
    QCOMPARE(colours.size(), 5);  // one colour per state
  }
};

LAPSURGIE_GUI_TEST(ArmsPanelTest)
#include "test_arms_panel.moc"
