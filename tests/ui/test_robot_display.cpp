// robot_display(): the Robot panel's words, tones and joint levels from
// bridge states as lapsurgie-g1-bridge writes them, without widgets.
#include <QtTest>
#include <cmath>

#include "gui_test_registry.hpp"
#include "lapsurgie/ui/robot_display.hpp"
#include "robot_states.hpp"

namespace {

namespace ui = lapsurgie::ui;
using lapsurgie::gui_test::active_state;
using lapsurgie::gui_test::arm_view;
using lapsurgie::gui_test::deg_to_rad;
using lapsurgie::gui_test::kElbow;
using lapsurgie::gui_test::kReceived;
using lapsurgie::gui_test::kWristPitch;

}  // namespace

class RobotDisplayTest : public QObject {
  Q_OBJECT

 private slots:
  void joints_are_classified_by_their_distance_to_the_nearer_limit() {
    const double lower = deg_to_rad(-90.0);
    const double upper = deg_to_rad(90.0);
    const auto level = [&](double q_deg) { return ui::joint_level(deg_to_rad(q_deg), lower, upper); };
    QCOMPARE(level(0.0), ui::JointLevel::normal);
    QCOMPARE(level(90.0 - ui::kJointWarningDeg - 0.1), ui::JointLevel::normal);
    QCOMPARE(level(90.0 - ui::kJointWarningDeg + 0.1), ui::JointLevel::warning);
    QCOMPARE(level(-90.0 + 5.0), ui::JointLevel::warning);
    QCOMPARE(level(90.0 - ui::kJointLimitDeg - 0.1), ui::JointLevel::warning);
    QCOMPARE(level(90.0 - ui::kJointLimitDeg + 0.1), ui::JointLevel::limit);
    QCOMPARE(level(-89.0), ui::JointLevel::limit);
    QCOMPARE(level(95.0), ui::JointLevel::limit);  // beyond the limit
    QCOMPARE(ui::joint_level(std::nan(""), lower, upper), ui::JointLevel::limit);
    QCOMPARE(ui::joint_level(0.0, upper, lower), ui::JointLevel::limit);  // no range
    QCOMPARE(ui::joint_level_name(ui::JointLevel::warning), QStringLiteral("warning"));
    QCOMPARE(ui::joint_level_text(ui::JointLevel::limit), QStringLiteral("AT LIMIT"));
    QCOMPARE(ui::joint_short_name("left_shoulder_pitch_joint"), QStringLiteral("shoulder pitch"));
    QCOMPARE(ui::joint_short_name("right_elbow_joint"), QStringLiteral("elbow"));
    QCOMPARE(ui::joint_short_name("right_wrist_yaw_joint"), QStringLiteral("wrist yaw"));
  }

  void the_phase_reads_as_a_word_on_a_tone() {
    const QLocale c = QLocale::c();
    const ui::RobotDisplay none = ui::robot_display(std::nullopt, 3.0, c);
    QCOMPARE(none.bridge.phase_text, QStringLiteral("NO ROBOT BRIDGE"));
    QCOMPARE(none.bridge.phase_tone, ui::Tone::neutral);
    QVERIFY(!none.bridge.can_release && !none.bridge.can_take_over);
    QCOMPARE(none.arms[0].mode_text, QStringLiteral("NO DATA"));
    QCOMPARE(none.arms[0].joints.size(), 7u);
    QCOMPARE(none.arms[0].joints[0].name, QStringLiteral("shoulder pitch"));

    const struct {
      const char* phase;
      double weight;
      const char* text;
      ui::Tone tone;
      bool release, take_over;
    } phases[] = {{"waiting_for_robot", 0.0, "WAITING FOR ROBOT", ui::Tone::neutral, false, false},
                  {"taking_over", 0.4, "TAKING OVER 40 %", ui::Tone::info, false, false},
                  {"active", 1.0, "ACTIVE", ui::Tone::ok, true, false},
                  {"releasing", 0.6, "RELEASING 60 %", ui::Tone::caution, false, false},
                  {"released", 0.0, "RELEASED", ui::Tone::neutral, false, true},
                  {"dancing", 1.0, "UNKNOWN PHASE \"dancing\"", ui::Tone::fault, false, false}};
    for (const auto& row : phases) {
      const ui::RobotDisplay shown = ui::robot_display(active_state(row.phase, row.weight), kReceived + 0.4, c);
      QCOMPARE(shown.bridge.phase_text, QString::fromUtf8(row.text));
      QCOMPARE(shown.bridge.phase_tone, row.tone);
      QCOMPARE(shown.bridge.can_release, row.release);
      QCOMPARE(shown.bridge.can_take_over, row.take_over);
    }

    const ui::RobotDisplay active = ui::robot_display(active_state(), kReceived + 0.02, c);
    QCOMPARE(active.bridge.variant_text, QStringLiteral("g1_29dof_rev_1_0"));
    QCOMPARE(active.bridge.lowstate_age_text, QStringLiteral("2.4 ms"));
    QCOMPARE(active.bridge.lowstate_counts_text, QStringLiteral("received 12000 · rejected 2 · CRC failures 1"));
    QCOMPARE(active.bridge.commands_text, QStringLiteral("11000"));
    QCOMPARE(active.bridge.state_age_text, QStringLiteral("20 ms"));

    // Older than kBridgeSilentS: the last words stay readable, never current.
    const ui::RobotDisplay silent = ui::robot_display(active_state(), kReceived + ui::kBridgeSilentS + 0.1, c);
    QCOMPARE(silent.bridge.phase_text, QStringLiteral("BRIDGE SILENT"));
    QCOMPARE(silent.bridge.phase_tone, ui::Tone::fault);
    QVERIFY(!silent.bridge.can_release);
    QVERIFY(silent.bridge.state_age_text.endsWith(QStringLiteral("last phase active")));
    QCOMPARE(silent.arms[0].mode_text, QStringLiteral("NO DATA"));
    QVERIFY(silent.arms[0].stale);
    // Before the first telemetry record the age is not judged.
    QCOMPARE(ui::robot_display(active_state(), std::nullopt, c).bridge.phase_text, QStringLiteral("ACTIVE"));
  }

  void each_arm_says_whether_it_follows_and_why_it_holds() {
    const QLocale c = QLocale::c();
    const ui::RobotDisplay shown = ui::robot_display(active_state(), kReceived, c);
    const ui::BridgeArmDisplay& left = shown.arms[0];
    QCOMPARE(left.mode_text, QStringLiteral("FOLLOWING"));
    QCOMPARE(left.mode_tone, ui::Tone::ok);
    QCOMPARE(left.cause_text, QString());
    QCOMPARE(left.ik_text, QStringLiteral("ok · 0.01 mm, 0.01°"));
    QCOMPARE(left.joints.size(), 7u);
    QCOMPARE(left.joints[kElbow].name, QStringLiteral("elbow"));
    QCOMPARE(left.joints[kElbow].level, ui::JointLevel::warning);
    QCOMPARE(left.joints[kWristPitch].level, ui::JointLevel::limit);
    QCOMPARE(left.joints[0].level, ui::JointLevel::normal);
    QCOMPARE(left.worst_level, ui::JointLevel::limit);
    QCOMPARE(left.joints[0].value_text, QStringLiteral("5.7°"));
    QVERIFY(std::abs(left.joints[kElbow].upper_deg - 120.0) < 0.01);

    const ui::BridgeArmDisplay& right = shown.arms[1];
    QCOMPARE(right.mode_text, QStringLiteral("HOLDING"));
    QCOMPARE(right.mode_tone, ui::Tone::fault);
    QCOMPARE(right.cause_text, QStringLiteral("IK unreachable"));
    QCOMPARE(right.ik_text, QStringLiteral("unreachable · 3.40 mm, 1.20°"));

    // Ordinary holds are amber; faults and anything unknown are red.
    const struct {
      const char* cause;
      ui::Tone tone;
    } causes[] = {{"no_command", ui::Tone::caution},   {"stale_command", ui::Tone::caution},
                  {"not_active", ui::Tone::caution},   {"invalid_command", ui::Tone::fault},
                  {"target_jump", ui::Tone::fault},    {"ik_limited", ui::Tone::fault},
                  {"joint_at_limit", ui::Tone::fault}, {"lowstate_stale", ui::Tone::fault},
                  {"lowstate_invalid", ui::Tone::fault}, {"gremlins", ui::Tone::fault}};
    for (const auto& row : causes) {
      const ui::BridgeArmDisplay arm = ui::bridge_arm_display(arm_view("left", "holding", row.cause), c);
      QCOMPARE(arm.mode_tone, row.tone);
      QVERIFY2(!arm.cause_text.isEmpty(), row.cause);
    }
    QCOMPARE(ui::bridge_arm_display(arm_view("left", "holding", "stale_command"), c).cause_text,
             QStringLiteral("stale command"));
    QCOMPARE(ui::bridge_arm_display(arm_view("left", "flying", "none"), c).mode_tone, ui::Tone::fault);
  }
};

LAPSURGIE_GUI_TEST(RobotDisplayTest)
#include "test_robot_display.moc"
