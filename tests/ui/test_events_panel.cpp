// The Events panel fed like the console feeds it: events queued in the
// RecordingControl and telemetry in its ring, both handed over by
// SessionPump::pumpOnce(); the acknowledge is the operator's click.
#include <QDir>
#include <QPushButton>
#include <QtTest>
#include <string>
#include <vector>

#include "gui_test_registry.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/supervisor.hpp"
#include "lapsurgie/ui/events_panel.hpp"
#include "lapsurgie/ui/session_pump.hpp"
#include "recording_control.hpp"

namespace {

using lapsurgie::teleop::Arm;
using lapsurgie::teleop::ArmState;
using lapsurgie::teleop::Event;
using lapsurgie::ui::EventsPanel;

const Event kMasterStale{1.234, Arm::left, "master_stale",
                         "left master sample 32 ms old (limit 20 ms): holding", true};

struct Rig {
  lapsurgie::gui_test::RecordingControl control{lapsurgie::teleop::default_config()};
  lapsurgie::ui::SessionPump pump{control};
  EventsPanel panel{control};
  double t = 0.0;

  Rig() {
    QObject::connect(&pump, &lapsurgie::ui::SessionPump::eventArrived, &panel, &EventsPanel::addEvent);
    QObject::connect(&pump, &lapsurgie::ui::SessionPump::telemetryArrived, &panel,
                     &EventsPanel::showTelemetry);
  }
  /// A tick bringing `events` and one record with the arms in these states.
  void tick(ArmState left, ArmState right, std::vector<Event> events = {}) {
    for (const Event& event : events) control.queue_event(event);
    lapsurgie::teleop::TelemetryRecord record;
    t += 0.002;
    record.t = t;
    record.arms[0].state = left;
    record.arms[1].state = right;
    record.any_fault_latched = left == ArmState::fault || right == ArmState::fault;
    control.push(record);
    pump.pumpOnce();
  }
};

}  // namespace

class EventsPanelTest : public QObject {
  Q_OBJECT

 private slots:
  void events_appear_as_rows_oldest_first() {
    Rig rig;
    const Event console_event{2.5, std::nullopt, "robot_state", "robot reports DISABLED", false};
    rig.tick(ArmState::ready, ArmState::ready, {kMasterStale, console_event});
    QTRY_COMPARE(rig.panel.rowCount(), 2);
    QCOMPARE(rig.panel.cellText(0, EventsPanel::arm_column), QStringLiteral("left"));
    QCOMPARE(rig.panel.cellText(0, EventsPanel::name_column), QStringLiteral("master_stale"));
    QCOMPARE(rig.panel.cellText(0, EventsPanel::message_column), QString::fromStdString(kMasterStale.message));
    QCOMPARE(rig.panel.cellText(0, EventsPanel::kind_column), QStringLiteral("FAULT"));  // latches: a word
    QCOMPARE(rig.panel.cellText(0, EventsPanel::loop_time_column), QLocale().toString(1.234, 'f', 3));
    QVERIFY(QTime::fromString(rig.panel.cellText(0, EventsPanel::arrival_column),
                              QStringLiteral("hh:mm:ss.zzz")).isValid());
    QCOMPARE(rig.panel.cellText(1, EventsPanel::arm_column), QStringLiteral("console"));
    QCOMPARE(rig.panel.cellText(1, EventsPanel::kind_column), QString());
    QCOMPARE(rig.panel.cellText(1, EventsPanel::message_column), QStringLiteral("robot reports DISABLED"));
  }

  void history_is_bounded() {
    Rig rig;
    const int extra = 5;
    for (int i = 0; i < EventsPanel::kMaxRows + extra; ++i) {
      rig.panel.addEvent(Event{0.001 * i, Arm::right, "speed_clamped", "event " + std::to_string(i), false});
    }
    QCOMPARE(rig.panel.rowCount(), EventsPanel::kMaxRows);
    QCOMPARE(rig.panel.cellText(0, EventsPanel::message_column), QStringLiteral("event %1").arg(extra));
    QCOMPARE(rig.panel.cellText(EventsPanel::kMaxRows - 1, EventsPanel::message_column),
             QStringLiteral("event %1").arg(EventsPanel::kMaxRows + extra - 1));
  }

  void acknowledge_is_offered_only_while_an_arm_is_in_fault() {
    Rig rig;
    QPushButton* acknowledge = rig.panel.acknowledgeButton();
    rig.tick(ArmState::ready, ArmState::ready);
    QTRY_VERIFY(!acknowledge->isEnabled());
    QCOMPARE(rig.panel.activeFaultsText(), QStringLiteral("None"));

    rig.tick(ArmState::fault, ArmState::ready, {kMasterStale});
    QTRY_VERIFY(acknowledge->isEnabled());
    QVERIFY2(rig.panel.activeFaultsText().startsWith(QStringLiteral("left: ")), qPrintable(rig.panel.activeFaultsText()));
    QVERIFY(rig.panel.activeFaultsText().contains(QString::fromStdString(kMasterStale.message)));
    QVERIFY(!rig.panel.activeFaultsText().contains(QStringLiteral("right")));

    // A second fault whose event arrives a tick before the record showing it.
    const Event jump{1.3, Arm::right, "master_jump", "right master jumped 31 mm (limit 20 mm): holding", true};
    rig.tick(ArmState::fault, ArmState::ready, {jump});
    rig.tick(ArmState::fault, ArmState::fault);
    QTRY_VERIFY(rig.panel.activeFaultsText().contains(QString::fromStdString(jump.message)));
    QVERIFY(rig.panel.activeFaultsText().contains(QString::fromStdString(kMasterStale.message)));
    rig.tick(ArmState::fault, ArmState::ready);
    QTRY_VERIFY(!rig.panel.activeFaultsText().contains(QStringLiteral("right")));

    QTest::mouseClick(acknowledge, Qt::LeftButton);
    QCOMPARE(rig.control.actions, (std::vector<std::string>{"acknowledge"}));

    // The supervisor refuses (the master is still stale): the answer is shown, the offer stays.
    const Event refused{1.5, Arm::left, std::string(lapsurgie::teleop::transition_events::acknowledge_refused),
                        "left: acknowledge refused, master still stale", false};
    rig.tick(ArmState::fault, ArmState::ready, {refused});
    QTRY_COMPARE(rig.panel.rowCount(), 3);
    QCOMPARE(rig.panel.cellText(2, EventsPanel::name_column), QStringLiteral("acknowledge_refused"));
    QVERIFY(rig.panel.acknowledgeResultText().contains(QString::fromStdString(refused.message)));
    QVERIFY(acknowledge->isEnabled());

    rig.panel.resize(800, 300);
    rig.panel.show();
    QVERIFY(rig.panel.grab().save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath("events_panel.png")));

    rig.tick(ArmState::ready, ArmState::ready);  // cause gone, acknowledged
    QTRY_VERIFY(!acknowledge->isEnabled());
    QCOMPARE(rig.panel.activeFaultsText(), QStringLiteral("None"));
  }
};

LAPSURGIE_GUI_TEST(EventsPanelTest)
#include "test_events_panel.moc"
