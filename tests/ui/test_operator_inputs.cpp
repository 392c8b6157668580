// What the window lets reach the loop on the operator's behalf:
// the keyboard stand-ins of the pedals count only where the configuration
// allows them (with a dVRK master: "pedals" keyboard or both), they are
// re-sent as a heartbeat, and an exception from the session at a Qt handler
// is caught there, told to the loop and shown — never thrown into Qt.
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QtTest>
#include <optional>

#include "console_rig.hpp"
#include "gui_test_registry.hpp"
#include "lapsurgie/kinematics/shipped_profiles.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/arms_panel.hpp"
#include "lapsurgie/ui/console_panels.hpp"
#include "lapsurgie/ui/controls_panel.hpp"
#include "lapsurgie/ui/instrument_panel_controller.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "recording_control.hpp"

namespace {

using lapsurgie::teleop::Arm;
using lapsurgie::teleop::PedalSource;
namespace ui = lapsurgie::ui;
namespace devices = lapsurgie::devices;

constexpr int kDdsTimeoutMs = 15000;  // discovery and the link's first samples on a busy machine
constexpr double kLoopSecondsWatched = 0.5;  // loop time a pedal that counts takes far less than to show

/// The operator-present key held on a window over a session as `--master
/// dvrk` would make it, with the configuration's `pedals`; whether the loop
/// then sees the pedal pressed (nullopt: the session or the loop did not run).
std::optional<bool> loop_sees_operator_present_key(int domain, PedalSource pedals, QString* note) {
  lapsurgie::gui_test::ConsoleRig rig(domain, [pedals](devices::SessionOptions& options) {
    options.config.pedals = pedals;
    options.keyboard_pedals_count = devices::keyboard_pedals_count_for(/*dvrk_master=*/true, pedals);
  });
  if (!rig.started()) {
    qWarning("%s", rig.problem().c_str());
    return std::nullopt;
  }
  ui::InstrumentPanelController instrument(lapsurgie::kinematics::shipped_profile());
  ui::MainWindow window(instrument);
  const ui::Preferences preferences;
  auto* panels = new ui::ConsolePanels(rig.session(), preferences, nullptr, &window);
  window.attach_console(*panels);
  panels->start();
  window.show();
  if (!QTest::qWaitForWindowExposed(&window)) return std::nullopt;
  *note = panels->controls()->findChild<QLabel*>(QStringLiteral("keyboardPedalsNote"))->text();
  const auto& telemetry = rig.session().telemetry();
  // The session runs: the loop writes records.
  if (!QTest::qWaitFor([&] { return telemetry.latest().has_value(); }, kDdsTimeoutMs)) return std::nullopt;

  QTest::keyPress(&window, preferences.operator_present_key[0].key());
  const double pressed_at = telemetry.latest()->t;
  // Watch the loop, not the clock: until it has run well past the press
  // (or seen the pedal, whichever first).
  const bool watched = QTest::qWaitFor(
      [&] {
        const auto latest = telemetry.latest();
        return latest->pedals.operator_present || latest->t > pressed_at + kLoopSecondsWatched;
      },
      kDdsTimeoutMs);
  if (!watched) return std::nullopt;
  const bool seen = telemetry.latest()->pedals.operator_present;
  QTest::keyRelease(&window, preferences.operator_present_key[0].key());
  window.close();
  return seen;
}

class OperatorInputsTest : public QObject {
  Q_OBJECT

 private slots:
  void withADvrkMasterTheKeyboardPedalsCountOnlyWhereTheConfigurationSaysSo() {
    // The shipped configuration: "pedals": "dvrk".
    QCOMPARE(lapsurgie::teleop::default_config().pedals, PedalSource::dvrk);
    QString note;
    QCOMPARE(loop_sees_operator_present_key(181, lapsurgie::teleop::default_config().pedals, &note),
             std::optional<bool>(false));
    QVERIFY2(note.contains(QStringLiteral("do not count")), qPrintable(note));
    QCOMPARE(loop_sees_operator_present_key(182, PedalSource::both, &note), std::optional<bool>(true));
    QVERIFY2(note.contains(QStringLiteral("stand in")), qPrintable(note));
    // Other masters (scripts, the interactive pad): the keys always count.
    QVERIFY(devices::keyboard_pedals_count_for(false, PedalSource::dvrk));
    QVERIFY(devices::keyboard_pedals_count_for(true, PedalSource::keyboard));
  }

  void theKeyboardPedalsAreResentAsAHeartbeat() {
    lapsurgie::gui_test::RecordingControl control(lapsurgie::teleop::default_config());
    QWidget window;
    auto* panels = new ui::ConsolePanels(control, ui::Preferences{}, nullptr, &window);
    panels->start();
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTest::keyPress(&window, ui::Preferences{}.clutch_key[0].key());
    const std::uint64_t posts = control.keyboard_posts;
    // Nothing changes, yet the state keeps coming (the loop lets it go
    // 200 ms after the last one: a stalled GUI thread holds no pedal).
    QTRY_VERIFY(control.keyboard_posts >= posts + 5);
    QCOMPARE(control.actions.back(), std::string("pedals clutch=1 operator=0 camera=0"));
    QTest::keyRelease(&window, ui::Preferences{}.clutch_key[0].key());
  }

  void anExceptionFromTheSessionIsCaughtToldToTheLoopAndShown() {
    lapsurgie::gui_test::RecordingControl control(lapsurgie::teleop::default_config());
    control.throw_on_engage = true;
    QWidget window;
    auto* panels = new ui::ConsolePanels(control, ui::Preferences{}, nullptr, &window);
    QSignalSpy shown(panels, &ui::ConsolePanels::internalError);
    panels->start();
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    panels->controls()->engageBothButton()->click();  // would throw into Qt's event loop
    QVERIFY(shown.count() >= 1);
    const QString text = shown.first().at(0).toString();
    QVERIFY2(text.contains(QStringLiteral("engage request")) && text.contains(QStringLiteral("refused")),
             qPrintable(text));
    QVERIFY(!control.actions.empty());
    QCOMPARE(control.actions.front(),
             std::string("internal error: engage request: the session refused to take the request"));
    // The window goes on: other actions still reach the session.
    control.throw_on_engage = false;
    panels->controls()->engageBothButton()->click();
    QCOMPARE(control.actions.back(), std::string("engage right"));
  }
};

}  // namespace

LAPSURGIE_GUI_TEST(OperatorInputsTest)
#include "test_operator_inputs.moc"
