// The Link panel's figures from records as the loop writes them, and the
// panel fed through SessionPump::pumpOnce() from a RecordingControl.
#include <QDir>
#include <QtTest>

#include "gui_test_registry.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/link_panel.hpp"
#include "lapsurgie/ui/session_pump.hpp"
#include "recording_control.hpp"

namespace {

using lapsurgie::teleop::TelemetryRecord;
using lapsurgie::ui::LinkFigures;

constexpr double kPeriod = 0.002;  // 500 Hz

TelemetryRecord record_at(std::uint64_t cycle, double lateness = 0.0001) {
  TelemetryRecord record;
  record.cycle = cycle;
  record.t = static_cast<double>(cycle) * kPeriod;
  record.lateness = lateness;
  return record;
}

}  // namespace

class LinkPanelTest : public QObject {
  Q_OBJECT

 private slots:
  void rate_over_the_last_second() {
    LinkFigures figures;
    QVERIFY(!figures.loop_rate_hz());
    QVERIFY(!figures.lateness_p99_s());
    for (std::uint64_t cycle = 0; cycle <= 1000; ++cycle) figures.add(record_at(cycle));  // 2 s
    QVERIFY(figures.loop_rate_hz());
    QCOMPARE(*figures.loop_rate_hz(), 500.0);
    QCOMPARE(figures.window_size(), 501u);  // only the last second: t ≥ 1.0 s

    // Records the GUI lost (every other one) do not lower the loop's rate.
    LinkFigures sparse;
    for (std::uint64_t cycle = 0; cycle <= 1000; cycle += 2) sparse.add(record_at(cycle));
    QCOMPARE(*sparse.loop_rate_hz(), 500.0);

    // A new session (time starts again) starts a new window.
    figures.add(record_at(3));
    QCOMPARE(figures.window_size(), 1u);
    QVERIFY(!figures.loop_rate_hz());
  }

  void lateness_p99_ignores_rarer_outliers() {
    LinkFigures figures;
    std::vector<TelemetryRecord> records;
    for (std::uint64_t cycle = 0; cycle < 500; ++cycle) {
      records.push_back(record_at(cycle, cycle % 100 == 0 ? 0.003 : 0.0001));  // 5 of 500 late: 1 %
    }
    figures.add(records);
    QCOMPARE(*figures.lateness_p99_s(), 0.0001);
    for (std::uint64_t cycle = 500; cycle < 510; ++cycle) figures.add(record_at(cycle, 0.003));
    QCOMPARE(*figures.lateness_p99_s(), 0.003);  // 14 of ~500 late: ~3 %
  }

  void panel_shows_link_and_loop_figures() {
    lapsurgie::gui_test::RecordingControl control{lapsurgie::teleop::default_config()};
    control.status.domain_id = 7;
    control.status.master_description = "dVRK over DDS domain 7 (MTML, MTMR)";
    control.status.configured_loop_rate = 500.0;
    control.status.rejected_inputs = 3;
    control.status.deadline_missed = 4;
    lapsurgie::ui::SessionPump pump{control};
    lapsurgie::ui::LinkPanel panel{control};
    QObject::connect(&pump, &lapsurgie::ui::SessionPump::telemetryArrived, &panel,
                     &lapsurgie::ui::LinkPanel::showTelemetry);
    for (std::uint64_t cycle = 0; cycle <= 250; ++cycle) {
      TelemetryRecord record = record_at(cycle, 0.0002);
      record.missed_deadlines = 2;
      record.robot = lapsurgie::teleop::RobotOperatingState::enabled;
      record.arms[0].robot_link_up = true;
      record.arms[0].measured_age = 0.003;
      record.arms[0].master_fresh = true;
      record.arms[0].master_age = 0.002;
      record.arms[1].master_age = 0.040;
      control.push(record);
    }
    pump.pumpOnce();
    const QLocale here;
    QTRY_COMPARE(panel.fieldText("leftRobotLinkValue"), QStringLiteral("up · 3 ms"));
    QCOMPARE(panel.fieldText("rightRobotLinkValue"), QStringLiteral("DOWN · no sample yet"));
    QCOMPARE(panel.fieldText("leftMasterValue"), QStringLiteral("fresh · 2 ms"));
    QCOMPARE(panel.fieldText("rightMasterValue"), QStringLiteral("STALE · 40 ms"));
    const QString rate = panel.fieldText("loopRateValue");
    QVERIFY2(rate.startsWith(here.toString(500.0, 'f', 1) + QStringLiteral(" Hz (configured 500 Hz")),
             qPrintable(rate));
    QCOMPARE(panel.fieldText("latenessValue"), here.toString(0.2, 'f', 3) + QStringLiteral(" ms"));
    QCOMPARE(panel.fieldText("missedDeadlinesValue"), QStringLiteral("2"));
    QCOMPARE(panel.fieldText("robotStateValue"), QStringLiteral("ENABLED"));
    QCOMPARE(panel.fieldText("domainValue"), QStringLiteral("7"));
    QCOMPARE(panel.fieldText("mastersValue"), QStringLiteral("dVRK over DDS domain 7 (MTML, MTMR)"));
    QCOMPARE(panel.fieldText("rejectedInputsValue"), QStringLiteral("3"));
    QCOMPARE(panel.fieldText("measuredDeadlinesValue"), QStringLiteral("4"));

    panel.show();
    QVERIFY(panel.grab().save(QDir(lapsurgie::gui_test::artifacts_dir()).filePath("link_panel.png")));
  }
};

LAPSURGIE_GUI_TEST(LinkPanelTest)
#include "test_link_panel.moc"
