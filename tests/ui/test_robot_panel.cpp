// The Robot panel fed through SessionPump::pumpOnce() from a
// RecordingControl: what it shows, that a release goes out only when
// confirmed and the bridge is active, and where the window docks it.
// robot_display() itself: test_robot_display.cpp.
#include <QDir>
#include <QDockWidget>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QtTest>
#include <cmath>

#include "gui_test_registry.hpp"
#include "lapsurgie/kinematics/shipped_profiles.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/console_panels.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"
#include "lapsurgie/ui/link_panel.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/robot_panel.hpp"
#include "lapsurgie/ui/session_pump.hpp"
#include "recording_control.hpp"
#include "robot_states.hpp"

namespace {

namespace ui = lapsurgie::ui;
using lapsurgie::gui_test::active_state;
using lapsurgie::gui_test::kReceived;
using lapsurgie::teleop::Arm;

lapsurgie::teleop::TelemetryRecord record_at(double t) {
  lapsurgie::teleop::TelemetryRecord record;
  record.t = t;
  record.cycle = static_cast<std::uint64_t>(std::lround(t * 500.0));
  return record;
}

QVariant bar_property(const ui::RobotPanel& panel, const QString& bar, const char* property) {
  const auto* widget = panel.findChild<QWidget*>(bar);
  return widget ? widget->property(property) : QVariant();
}

}  // namespace

class RobotPanelTest : public QObject {
  Q_OBJECT

 private slots:
  void panel_shows_no_bridge_then_its_state_then_silence() {
    lapsurgie::gui_test::RecordingControl control{lapsurgie::teleop::default_config()};
    ui::SessionPump pump{control};
    ui::RobotPanel panel{control};
    panel.setLocale(QLocale::c());
    QObject::connect(&pump, &ui::SessionPump::telemetryArrived, &panel, &ui::RobotPanel::showTelemetry);
    QSignalSpy appeared(&panel, &ui::RobotPanel::bridgeAppeared);
    control.push(record_at(kReceived));
    pump.pumpOnce();
    QTRY_COMPARE(panel.phaseText(), QStringLiteral("NO ROBOT BRIDGE"));
    QCOMPARE(panel.fieldText("leftModeLabel"), QStringLiteral("NO DATA"));
    QVERIFY(!panel.releaseButton()->isEnabled());
    QVERIFY(!panel.takeOverButton()->isEnabled());
    QCOMPARE(appeared.count(), 0);

    control.bridge = active_state();
    control.push(record_at(kReceived + 0.02));
    pump.pumpOnce();
    QTRY_COMPARE(panel.phaseText(), QStringLiteral("ACTIVE"));
    QCOMPARE(panel.phaseTone(), QStringLiteral("ok"));
    QCOMPARE(appeared.count(), 1);
    QCOMPARE(panel.fieldText("variantValue"), QStringLiteral("g1_29dof_rev_1_0"));
    QCOMPARE(panel.fieldText("lowstateAgeValue"), QStringLiteral("2.4 ms"));
    QCOMPARE(panel.fieldText("lowstateCountsValue"), QStringLiteral("received 12000 · rejected 2 · CRC failures 1"));
    QCOMPARE(panel.fieldText("commandsValue"), QStringLiteral("11000"));
    QCOMPARE(panel.fieldText("stateAgeValue"), QStringLiteral("20 ms"));
    QCOMPARE(panel.fieldText("leftModeLabel"), QStringLiteral("FOLLOWING"));
    QCOMPARE(panel.column(Arm::left)->property("modeTone").toString(), QStringLiteral("ok"));
    QCOMPARE(panel.fieldText("rightModeLabel"), QStringLiteral("HOLDING"));
    QCOMPARE(panel.column(Arm::right)->property("modeTone").toString(), QStringLiteral("fault"));
    QCOMPARE(panel.fieldText("rightCauseLabel"), QStringLiteral("IK unreachable"));
    QCOMPARE(panel.fieldText("rightMessageLabel"), QStringLiteral("target 0.91 m from the shoulder, reach 0.55 m"));
    QCOMPARE(panel.fieldText("rightIkValue"), QStringLiteral("unreachable · 3.40 mm, 1.20°"));

    // The bars: names, values, classes, also as accessible text.
    QCOMPARE(panel.fieldText("leftJointName3"), QStringLiteral("elbow"));
    QCOMPARE(panel.fieldText("leftJointValue3"), QStringLiteral("115.0°"));
    QCOMPARE(bar_property(panel, "leftJointBar3", "levelText").toString(), QStringLiteral("near limit"));
    QCOMPARE(bar_property(panel, "leftJointBar5", "levelText").toString(), QStringLiteral("AT LIMIT"));
    QCOMPARE(bar_property(panel, "leftJointBar0", "levelText").toString(), QString());
    QCOMPARE(bar_property(panel, "leftJointBar3", "levelName").toString(), QStringLiteral("warning"));
    QCOMPARE(bar_property(panel, "leftJointBar5", "levelName").toString(), QStringLiteral("limit"));
    QCOMPARE(bar_property(panel, "leftJointBar0", "levelName").toString(), QStringLiteral("normal"));
    QVERIFY(std::abs(bar_property(panel, "leftJointBar3", "measuredDeg").toDouble() - 115.0) < 0.01);
    QVERIFY(std::abs(bar_property(panel, "leftJointBar3", "commandedDeg").toDouble() - 116.0) < 0.01);
    QVERIFY(std::abs(bar_property(panel, "leftJointBar3", "lowerDeg").toDouble() + 60.0) < 0.01);
    QVERIFY(std::abs(bar_property(panel, "leftJointBar3", "upperDeg").toDouble() - 120.0) < 0.01);
    const auto* elbow = panel.findChild<QWidget*>(QStringLiteral("leftJointBar3"));
    QVERIFY(elbow);
    QCOMPARE(elbow->accessibleName(), QStringLiteral("elbow"));
    QCOMPARE(elbow->accessibleDescription(),
             QStringLiteral("measured 115.0°, commanded 116.0°, range -60.0° to 120.0°, near limit"));

    panel.resize(panel.minimumSizeHint().width(), panel.sizeHint().height());
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    QVERIFY(panel.grab().save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath("robot_panel.png")));

    // The loop goes on, the bridge says nothing more.
    control.push(record_at(kReceived + ui::kBridgeSilentS + 0.1));
    pump.pumpOnce();
    QTRY_COMPARE(panel.phaseText(), QStringLiteral("BRIDGE SILENT"));
    QCOMPARE(panel.phaseTone(), QStringLiteral("fault"));
    QVERIFY(!panel.releaseButton()->isEnabled());
    QCOMPARE(panel.fieldText("leftModeLabel"), QStringLiteral("NO DATA"));
    QCOMPARE(bar_property(panel, "leftJointBar3", "stale").toBool(), true);
    QVERIFY(panel.grab().save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath("robot_panel_silent.png")));
  }

  void release_goes_out_only_when_confirmed_and_active() {
    lapsurgie::gui_test::RecordingControl control{lapsurgie::teleop::default_config()};
    ui::RobotPanel panel{control};
    int asked = 0;
    bool answer = false;
    panel.setReleaseConfirmer([&](QWidget* parent) {
      ++asked;
      return parent == &panel && answer;
    });

    control.bridge = active_state("taking_over", 0.5);
    panel.refresh(kReceived);
    QVERIFY(!panel.releaseButton()->isEnabled());
    QTest::mouseClick(panel.releaseButton(), Qt::LeftButton);
    QCOMPARE(asked, 0);

    control.bridge = active_state();
    panel.refresh(kReceived);
    QTRY_VERIFY(panel.releaseButton()->isEnabled());
    QVERIFY(!panel.takeOverButton()->isEnabled());
    panel.releaseButton()->click();  // declined
    QCOMPARE(asked, 1);
    QVERIFY(control.actions.empty());
    QVERIFY(panel.fieldText("requestNote").startsWith(QStringLiteral("Release cancelled")));

    answer = true;
    panel.releaseButton()->click();  // accepted
    QCOMPARE(asked, 2);
    QCOMPARE(control.actions, std::vector<std::string>{"bridge release"});
    QVERIFY(panel.fieldText("requestNote").startsWith(QStringLiteral("Release requested")));

    // The bridge left `active` while the dialog was open: nothing is sent.
    control.actions.clear();
    panel.setReleaseConfirmer([&](QWidget*) {
      control.bridge = active_state("releasing", 0.8);
      return true;
    });
    panel.releaseButton()->click();
    QVERIFY(control.actions.empty());
    QVERIFY(panel.fieldText("requestNote").startsWith(QStringLiteral("Release not sent")));
    QVERIFY(!panel.releaseButton()->isEnabled());
  }

  void the_default_confirmation_warns_and_defaults_to_cancel() {
    QWidget parent;
    for (const bool accept : {false, true}) {
      QString text;
      bool cancel_is_default = false;
      // Answers the dialog once it is up (polled: no fixed wait).
      QTimer answer;
      QObject::connect(&answer, &QTimer::timeout, [&] {
        auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
        if (!box) return;
        answer.stop();
        text = box->text() + QLatin1Char(' ') + box->informativeText();
        cancel_is_default = box->defaultButton() == box->button(QMessageBox::Cancel);
        QAbstractButton* release = nullptr;
        for (QAbstractButton* button : box->buttons()) {
          if (box->buttonRole(button) == QMessageBox::DestructiveRole) release = button;
        }
        (accept && release ? release : box->button(QMessageBox::Cancel))->click();
      });
      answer.start(10);
      QCOMPARE(ui::RobotPanel::confirm_release_dialog(&parent), accept);
      QVERIFY(cancel_is_default);
      QVERIFY2(text.contains(QStringLiteral("out of the trocars")), qPrintable(text));
      QVERIFY2(text.contains(QStringLiteral("moves them")), qPrintable(text));
      QVERIFY2(text.contains(QStringLiteral("refuses the release while an arm follows")), qPrintable(text));
    }
  }

  void take_over_only_when_released() {
    lapsurgie::gui_test::RecordingControl control{lapsurgie::teleop::default_config()};
    ui::RobotPanel panel{control};
    panel.setReleaseConfirmer([](QWidget*) { return true; });
    for (const char* phase : {"waiting_for_robot", "taking_over", "active", "releasing"}) {
      control.bridge = active_state(phase);
      panel.refresh(kReceived);
      QVERIFY2(!panel.takeOverButton()->isEnabled(), phase);
      QTest::mouseClick(panel.takeOverButton(), Qt::LeftButton);
    }
    QVERIFY(control.actions.empty());

    control.bridge = active_state("released", 0.0);
    panel.refresh(kReceived);
    QTRY_VERIFY(panel.takeOverButton()->isEnabled());
    QVERIFY(!panel.releaseButton()->isEnabled());
    panel.takeOverButton()->click();
    QCOMPARE(control.actions, std::vector<std::string>{"bridge takeover"});

    // A silent bridge is asked nothing.
    panel.refresh(kReceived + ui::kBridgeSilentS + 0.1);
    QVERIFY(!panel.takeOverButton()->isEnabled());
  }

  void console_panels_feed_it_and_the_window_docks_it_beside_the_link() {
    lapsurgie::gui_test::RecordingControl control{lapsurgie::teleop::default_config()};
    ui::InstrumentPanelController instrument(lapsurgie::kinematics::shipped_profile());
    ui::MainWindow window(instrument);
    auto* panels = new ui::ConsolePanels(control, ui::Preferences{}, nullptr, &window);
    QVERIFY(panels->robot());
    window.attach_console(*panels);
    auto* link = window.findChild<QDockWidget*>(QStringLiteral("linkDock"));
    auto* robot = window.findChild<QDockWidget*>(QStringLiteral("robotDock"));
    QVERIFY(link && robot);
    QVERIFY(window.tabifiedDockWidgets(link).contains(robot));
    window.resize(1440, 900);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    panels->start();  // the pump at ConsolePanels::kDisplayRateHz
    QTRY_COMPARE(panels->robot()->phaseText(), QStringLiteral("NO ROBOT BRIDGE"));
    // Tabs behind stay "visible" to Qt, covered: what shows is the visible region.
    QTRY_VERIFY(!panels->link()->visibleRegion().isEmpty());  // the Link tab is in front
    QVERIFY(panels->robot()->visibleRegion().isEmpty());

    control.bridge = active_state();
    QTRY_COMPARE(panels->robot()->phaseText(), QStringLiteral("ACTIVE"));
    QTRY_VERIFY(!panels->robot()->visibleRegion().isEmpty());  // a bridge reports: its tab comes to the front
    QVERIFY(panels->link()->visibleRegion().isEmpty());
    // In the dock's first width the panel needs no sideways scrolling.
    auto* scroll = window.findChild<QScrollArea*>(QStringLiteral("robotPanelScroll"));
    QVERIFY(scroll);
    QVERIFY2(scroll->viewport()->width() >= panels->robot()->minimumSizeHint().width(),
             qPrintable(QStringLiteral("%1 < %2").arg(scroll->viewport()->width()).arg(
                 panels->robot()->minimumSizeHint().width())));
    QVERIFY(!scroll->horizontalScrollBar()->isVisible());
    QVERIFY(window.grab().save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath("main_window_robot.png")));
    window.close();
  }
};

LAPSURGIE_GUI_TEST(RobotPanelTest)
#include "test_robot_panel.moc"
