// The Controls panel and the keyboard pedals, operated like an operator
// would (buttons, shortcuts and keys on a shown window), checked on what
// reaches the ConsoleControl (RecordingControl::actions).
#include <QDir>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalSpy>
#include <QVBoxLayout>
#include <QtTest>
#include <string>
#include <vector>

#include "gui_test_registry.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/controls_panel.hpp"
#include "lapsurgie/ui/keyboard_pedals.hpp"
#include "lapsurgie/ui/session_pump.hpp"
#include "recording_control.hpp"

namespace {

using lapsurgie::teleop::Arm;
using lapsurgie::teleop::TelemetryRecord;
using lapsurgie::ui::Pedal;
using Actions = std::vector<std::string>;

struct Rig {
  lapsurgie::gui_test::RecordingControl control{lapsurgie::teleop::default_config()};
  lapsurgie::ui::SessionPump pump{control};
  lapsurgie::ui::Preferences preferences;
  lapsurgie::ui::ControlsPanel panel{control, preferences};
  double t = 0.0;

  Rig() {
    QObject::connect(&pump, &lapsurgie::ui::SessionPump::telemetryArrived, &panel,
                     &lapsurgie::ui::ControlsPanel::showTelemetry);
  }
  void show(double scale, lapsurgie::teleop::Pedals pedals = {}) {
    TelemetryRecord record;
    t += 0.002;
    record.t = t;
    record.scale = scale;
    record.pedals = pedals;
    control.push(record);
    pump.pumpOnce();
  }
  /// The actions since the last call.
  Actions take_actions() { return std::exchange(control.actions, {}); }
};

std::string pedals_action(bool clutch, bool operator_present, bool camera) {
  return "pedals clutch=" + std::to_string(int{clutch}) + " operator=" + std::to_string(int{operator_present}) +
         " camera=" + std::to_string(int{camera});
}

}  // namespace

class ControlsPanelTest : public QObject {
  Q_OBJECT

 private slots:
  void buttons_forward_engage_requests() {
    Rig rig;
    rig.panel.engageButton(Arm::left)->click();
    rig.panel.disengageButton(Arm::right)->click();
    QCOMPARE(rig.take_actions(), (Actions{"engage left", "disengage right"}));
    rig.panel.engageBothButton()->click();
    QCOMPARE(rig.take_actions(), (Actions{"engage left", "engage right"}));
    rig.panel.disengageBothButton()->click();
    QCOMPARE(rig.take_actions(), (Actions{"disengage left", "disengage right"}));
  }

  void shortcuts_work_anywhere_in_the_window() {
    Rig rig;
    QWidget window;  // the panel docked in a window, focus elsewhere in it
    auto* layout = new QVBoxLayout(&window);
    auto* other_field = new QLineEdit(&window);
    layout->addWidget(other_field);
    rig.panel.setParent(&window);
    layout->addWidget(&rig.panel);
    window.show();
    QVERIFY(QTest::qWaitForWindowActive(&window));
    other_field->setFocus();
    QTRY_VERIFY(other_field->hasFocus());

    QTest::keyClick(other_field, Qt::Key_L, Qt::ControlModifier);
    QTRY_COMPARE(rig.control.actions, (Actions{"engage left"}));
    rig.take_actions();
    QTest::keyClick(other_field, Qt::Key_R, Qt::ControlModifier);
    QTRY_COMPARE(rig.control.actions, (Actions{"engage right"}));
    rig.take_actions();
    QTest::keyClick(other_field, Qt::Key_B, Qt::ControlModifier);
    QTRY_COMPARE(rig.control.actions, (Actions{"engage left", "engage right"}));
    rig.take_actions();
    QTest::keyClick(other_field, Qt::Key_Escape);
    QTRY_COMPARE(rig.control.actions, (Actions{"disengage left", "disengage right"}));

    QVERIFY(window.grab().save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath("controls_panel.png")));
    rig.panel.setParent(nullptr);  // the rig owns the panel, not the window
  }

  void scale_is_forwarded_and_shows_the_loops_value() {
    Rig rig;
    QDoubleSpinBox* scale = rig.panel.scaleSpinBox();
    QCOMPARE(scale->minimum(), 0.05);
    QCOMPARE(scale->maximum(), 1.0);
    QCOMPARE(scale->singleStep(), 0.05);
    rig.show(0.2);
    QTRY_COMPARE(scale->value(), 0.2);
    QVERIFY(rig.take_actions().empty());  // showing the loop's value requests nothing

    scale->stepUp();  // the operator's click on the arrow
    QCOMPARE(rig.take_actions(), (Actions{"scale 0.25"}));
    rig.show(0.2);  // the loop has not applied it yet: the request stays shown
    QCOMPARE(scale->value(), 0.25);
    rig.show(0.25);
    QCOMPARE(scale->value(), 0.25);
    rig.show(0.5);  // changed elsewhere: the panel follows the loop
    QTRY_COMPARE(scale->value(), 0.5);
    QVERIFY(rig.take_actions().empty());
    QVERIFY(rig.panel.scaleErrorLabel()->text().isEmpty());
  }

  void orientation_mode_is_forwarded() {
    Rig rig;
    QVERIFY(rig.panel.relativeButton()->isChecked());  // the default configuration
    rig.panel.absoluteButton()->click();
    rig.panel.relativeButton()->click();
    QCOMPARE(rig.take_actions(), (Actions{"absolute on", "absolute off"}));
  }

  void pedal_indicators_show_the_loops_pedals_and_keys() {
    Rig rig;
    QLabel* clutch = rig.panel.pedalIndicator(Pedal::clutch);
    QLabel* present = rig.panel.pedalIndicator(Pedal::operator_present);
    QVERIFY(clutch->text().contains(QStringLiteral("Clutch [F6]")));
    QVERIFY(present->text().contains(QStringLiteral("Operator present [F5]")));
    QVERIFY(rig.panel.pedalIndicator(Pedal::camera)->text().contains(QStringLiteral("Camera [F7]")));

    rig.show(0.2, {.clutch = true, .operator_present = false, .camera = false});
    QTRY_VERIFY(clutch->property("pressed").toBool());
    QVERIFY(clutch->text().contains(QStringLiteral("PRESSED")));
    QVERIFY(!present->property("pressed").toBool());
    QVERIFY(present->text().contains(QStringLiteral("released")));
    rig.show(0.2, {.clutch = false, .operator_present = true, .camera = false});
    QTRY_VERIFY(!clutch->property("pressed").toBool());
    QVERIFY(present->property("pressed").toBool());

    lapsurgie::ui::Preferences preferences;
    preferences.clutch_key = QKeySequence(Qt::Key_F9);
    rig.panel.setPreferences(preferences);
    QVERIFY2(clutch->text().contains(QStringLiteral("Clutch [F9]")), qPrintable(clutch->text()));
  }
};

class KeyboardPedalsTest : public QObject {
  Q_OBJECT

 private slots:
  void pedal_keys_press_and_release_ignoring_auto_repeat() {
    lapsurgie::gui_test::RecordingControl control{lapsurgie::teleop::default_config()};
    lapsurgie::ui::Preferences preferences;
    preferences.clutch_key = QKeySequence(Qt::Key_C);  // a letter: shows the key is consumed
    lapsurgie::ui::KeyboardPedals pedals{preferences};
    QObject::connect(&pedals, &lapsurgie::ui::KeyboardPedals::pedalsChanged,
                     [&control](const lapsurgie::teleop::Pedals& state) { control.set_keyboard_pedals(state); });
    QLineEdit field;
    field.show();
    QVERIFY(QTest::qWaitForWindowActive(&field));

    QTest::keyPress(&field, Qt::Key_C);
    QVERIFY(pedals.pedals().clutch);
    QCOMPARE(control.actions, (Actions{pedals_action(true, false, false)}));
    QKeyEvent repeat(QEvent::KeyPress, Qt::Key_C, Qt::NoModifier, QStringLiteral("c"), /*autorep=*/true);
    QApplication::sendEvent(&field, &repeat);
    QCOMPARE(control.actions.size(), 1u);  // a held key repeats; the pedal stays pressed once
    QTest::keyRelease(&field, Qt::Key_C);
    QVERIFY(!pedals.pedals().clutch);
    QCOMPARE(control.actions, (Actions{pedals_action(true, false, false), pedals_action(false, false, false)}));
    QVERIFY(field.text().isEmpty());  // consumed: the field never saw the pedal key

    QTest::keyClick(&field, Qt::Key_X);  // any other key is the field's
    QCOMPARE(field.text(), QStringLiteral("x"));
    QCOMPARE(control.actions.size(), 2u);
  }

  void losing_focus_releases_every_pedal() {
    lapsurgie::ui::KeyboardPedals pedals{lapsurgie::ui::Preferences{}};
    QSignalSpy changed(&pedals, &lapsurgie::ui::KeyboardPedals::pedalsChanged);
    QWidget window;
    window.show();
    QVERIFY(QTest::qWaitForWindowActive(&window));

    QTest::keyPress(&window, Qt::Key_F5);  // operator present
    QTest::keyPress(&window, Qt::Key_F7);  // camera
    QVERIFY(pedals.pedals().operator_present && pedals.pedals().camera);
    QCOMPARE(changed.count(), 2);
    QEvent deactivate(QEvent::ApplicationDeactivate);  // what Qt sends when another application takes focus
    QCoreApplication::sendEvent(qApp, &deactivate);
    QCOMPARE(changed.count(), 3);  // released at once, in one report
    const auto released = changed.last().at(0).value<lapsurgie::teleop::Pedals>();
    QVERIFY(!released.operator_present && !released.camera && !released.clutch);

    QTest::keyPress(&window, Qt::Key_F5);
    QVERIFY(pedals.pedals().operator_present);
    // What Qt sends to the application when the platform reports no focus
    // (the offscreen platform never does: it keeps a hidden window focused).
    QApplicationStateChangeEvent inactive(Qt::ApplicationInactive);
    QCoreApplication::sendEvent(qApp, &inactive);
    QVERIFY(!pedals.pedals().operator_present);

    QTest::keyPress(&window, Qt::Key_F6);
    QVERIFY(pedals.pedals().clutch);
    pedals.setPreferences(lapsurgie::ui::Preferences{});  // new keys: nothing stays held
    QVERIFY(!pedals.pedals().clutch);
  }
};

LAPSURGIE_GUI_TEST(ControlsPanelTest)
LAPSURGIE_GUI_TEST(KeyboardPedalsTest)
#include "test_controls_panel.moc"
