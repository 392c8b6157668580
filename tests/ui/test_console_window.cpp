// The whole console window on a real session: the real loop, real Fast DDS
// on loopback and a patient side in this process. Operator actions go in
// through keys and buttons, as an operator gives them; what the window
// shows is the supervisor's answer.
#include <QDockWidget>
#include <QPushButton>
#include <QSettings>
#include <QtTest>

#include "console_rig.hpp"
#include "recording_control.hpp"
#include "gui_test_registry.hpp"
#include "lapsurgie/kinematics/shipped_profiles.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/arms_panel.hpp"
#include "lapsurgie/ui/console_panels.hpp"
#include "lapsurgie/ui/controls_panel.hpp"
#include "lapsurgie/ui/events_panel.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/plots_panel.hpp"

namespace {

using lapsurgie::teleop::Arm;
namespace ui = lapsurgie::ui;

constexpr int kDdsTimeoutMs = 15000;  // discovery and the link's first samples on a busy machine

bool has_event(const ui::EventsPanel& events, const QString& name) {
  for (int row = 0; row < events.rowCount(); ++row) {
    if (events.cellText(row, ui::EventsPanel::name_column) == name) return true;
  }
  return false;
}

void save_screenshot(QWidget& window, const QString& name) {
  const QImage screenshot = window.grab().toImage();
  QVERIFY(!screenshot.isNull());
  QVERIFY(screenshot.save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath(name)));
}

class ConsoleWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void theLayoutIsKeptInQSettings() {
    lapsurgie::gui_test::RecordingControl control(lapsurgie::teleop::default_config());
    ui::InstrumentPanelController instrument(lapsurgie::kinematics::shipped_profile());
    {
      ui::MainWindow window(instrument);
      auto* panels = new ui::ConsolePanels(control, ui::Preferences{}, nullptr, &window);
      window.attach_console(*panels);
      window.present();  // nothing saved yet: maximised with the default layout
      QVERIFY(QTest::qWaitForWindowExposed(&window));
      QTRY_VERIFY(window.isMaximized());
      auto* events = window.findChild<QDockWidget*>(QStringLiteral("eventsDock"));
      QVERIFY(events && events->isVisible());
      events->close();  // the operator closes the Events dock …
      window.close();   // … and quits: the layout is saved
    }
    ui::MainWindow window(instrument);
    auto* panels = new ui::ConsolePanels(control, ui::Preferences{}, nullptr, &window);
    window.attach_console(*panels);
    window.present();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto* events = window.findChild<QDockWidget*>(QStringLiteral("eventsDock"));
    QVERIFY(events);
    QVERIFY(!events->isVisible());  // … and finds it closed next time
    window.close();
  }

  void aLayoutSavedOnAScreenThatIsGoneIsNotRestored() {
    // Saved on a larger monitor, unplugged since: the frame fits no screen now.
    QSettings settings;
    settings.setValue(QStringLiteral("window/geometry"), QByteArray("saved elsewhere"));
    settings.setValue(QStringLiteral("window/frame"), QRect(2500, 0, 2560, 1440));
    settings.setValue(QStringLiteral("window/maximized"), false);
    lapsurgie::gui_test::RecordingControl control(lapsurgie::teleop::default_config());
    ui::InstrumentPanelController instrument(lapsurgie::kinematics::shipped_profile());
    ui::MainWindow window(instrument);
    QVERIFY(!window.restore_layout());
    window.present();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTRY_VERIFY(window.isMaximized());
    QVERIFY(window.screen()->availableGeometry().contains(window.frameGeometry()));
    window.close();
    settings.clear();
  }

  void operatorEngagesClutchesAndAcknowledgesAFaultOnlyOnceItsCauseIsGone() {
    lapsurgie::gui_test::ConsoleRig rig(171);
    QVERIFY2(rig.started(), rig.problem().c_str());
    ui::InstrumentPanelController instrument(lapsurgie::kinematics::shipped_profile());
    ui::MainWindow window(instrument);
    const ui::Preferences preferences;
    auto* panels = new ui::ConsolePanels(rig.session(), preferences, rig.hands(), &window);
    window.attach_console(*panels);
    panels->start();
    window.resize(1440, 900);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ui::ArmColumn& left = *panels->arms()->column(Arm::left);
    ui::ArmColumn& right = *panels->arms()->column(Arm::right);
    ui::EventsPanel& events = *panels->events();

    // The robot link comes up: both arms ready, nothing engages by itself.
    QTRY_COMPARE_WITH_TIMEOUT(left.stateText(), QStringLiteral("READY"), kDdsTimeoutMs);
    QTRY_COMPARE_WITH_TIMEOUT(right.stateText(), QStringLiteral("READY"), kDdsTimeoutMs);
    QVERIFY(!events.acknowledgeButton()->isEnabled());

    // Operator present (a held key, like a foot switch) and Engage both.
    QTest::keyPress(&window, preferences.operator_present_key[0].key());
    panels->controls()->engageBothButton()->click();
    QTRY_COMPARE_WITH_TIMEOUT(left.stateText(), QStringLiteral("ENGAGED"), kDdsTimeoutMs);
    QTRY_COMPARE_WITH_TIMEOUT(right.stateText(), QStringLiteral("ENGAGED"), kDdsTimeoutMs);
    QTRY_VERIFY_WITH_TIMEOUT(has_event(events, QStringLiteral("engaged")), kDdsTimeoutMs);

    // Clutch pedal by key: held → clutched, released → engaged again.
    QTest::keyPress(&window, preferences.clutch_key[0].key());
    QTRY_COMPARE_WITH_TIMEOUT(left.stateText(), QStringLiteral("CLUTCHED"), kDdsTimeoutMs);
    QTest::keyRelease(&window, preferences.clutch_key[0].key());
    QTRY_COMPARE_WITH_TIMEOUT(left.stateText(), QStringLiteral("ENGAGED"), kDdsTimeoutMs);

    // Plots receive the published θ (the pad bends nothing: θ stays at neutral's).
    QTRY_VERIFY_WITH_TIMEOUT(panels->plots()->pointCount(Arm::left) > 10, kDdsTimeoutMs);
    save_screenshot(window, QStringLiteral("main_window_engaged.png"));

    // The robot goes quiet: a latched fault, in the arms and in Events.
    rig.set_robot_publishing(false);
    QTRY_COMPARE_WITH_TIMEOUT(left.stateText(), QStringLiteral("FAULT"), kDdsTimeoutMs);
    QTRY_VERIFY_WITH_TIMEOUT(has_event(events, QStringLiteral("robot_link_lost")), kDdsTimeoutMs);
    QTRY_VERIFY_WITH_TIMEOUT(events.acknowledgeButton()->isEnabled(), kDdsTimeoutMs);
    QVERIFY(!events.activeFaultsText().isEmpty());

    // Acknowledge while the cause persists: refused, the fault stays.
    events.acknowledgeButton()->click();
    QTRY_VERIFY_WITH_TIMEOUT(has_event(events, QStringLiteral("acknowledge_refused")), kDdsTimeoutMs);
    QCOMPARE(left.stateText(), QStringLiteral("FAULT"));
    QVERIFY(events.acknowledgeButton()->isEnabled());

    // The link returns: the cause clears, and only now Acknowledge works.
    rig.set_robot_publishing(true);
    QTRY_VERIFY_WITH_TIMEOUT(has_event(events, QStringLiteral("fault_cause_cleared")), kDdsTimeoutMs);
    QCOMPARE(left.stateText(), QStringLiteral("FAULT"));
    events.acknowledgeButton()->click();
    QTRY_VERIFY_WITH_TIMEOUT(left.stateText() != QStringLiteral("FAULT"), kDdsTimeoutMs);
    QTRY_COMPARE_WITH_TIMEOUT(right.stateText(), QStringLiteral("READY"), kDdsTimeoutMs);
    QTRY_VERIFY_WITH_TIMEOUT(!events.acknowledgeButton()->isEnabled(), kDdsTimeoutMs);

    save_screenshot(window, QStringLiteral("main_window.png"));
    QTest::keyRelease(&window, preferences.operator_present_key[0].key());
    window.close();
  }
};

}  // namespace

LAPSURGIE_GUI_TEST(ConsoleWindowTest)
#include "test_console_window.moc"
