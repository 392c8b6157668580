// The live θ plots fed like the console feeds them: records in the loop's
// real ring (RecordingControl), handed over by SessionPump::pumpOnce() in
// batches of ~33 records (1 kHz loop, 30 Hz GUI), checked on the charts'
// series themselves.
#include <QChart>
#include <QChartView>
#include <QFile>
#include <QImage>
#include <QLineSeries>
#include <QPushButton>
#include <QSignalSpy>
#include <QtMath>
#include <QtTest>
#include <algorithm>
#include <functional>

#include "gui_test_registry.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/plots_panel.hpp"
#include "lapsurgie/ui/session_pump.hpp"
#include "recording_control.hpp"

namespace {

using lapsurgie::teleop::Arm;
using lapsurgie::teleop::TelemetryRecord;

constexpr double kLoopPeriod = 0.001;  // 1 kHz
constexpr int kRecordsPerTick = 33;    // 30 Hz ticks
constexpr double kWarningBandDeg = 40.0;
constexpr int kMaxPointsIn10s = 1001;  // 10 s at one point per 10 ms, both ends

struct ArmSample {
  bool published = true;
  double theta1_deg = 0.0;
  double theta2_deg = 0.0;
  double insertion_mm = 100.0;
};
using Generator = std::function<std::array<ArmSample, 2>(double t)>;

TelemetryRecord make_record(double t, const std::array<ArmSample, 2>& arms) {
  TelemetryRecord record;
  record.t = t;
  for (Arm arm : lapsurgie::teleop::kArms) {
    const ArmSample& in = arms[lapsurgie::teleop::index_of(arm)];
    auto& out = record.arms[lapsurgie::teleop::index_of(arm)];
    out.published = in.published;
    out.theta1 = qDegreesToRadians(in.theta1_deg);
    out.theta2 = qDegreesToRadians(in.theta2_deg);
    out.insertion = in.insertion_mm / 1000.0;
  }
  return record;
}

std::array<ArmSample, 2> steady(double theta1_deg) {
  return {ArmSample{true, theta1_deg, -theta1_deg, 100.0}, ArmSample{true, theta1_deg, 0.0, 80.0}};
}

// The console's wiring: a session's control, its pump and the panel.
struct Rig {
  lapsurgie::gui_test::RecordingControl control{lapsurgie::teleop::default_config()};
  lapsurgie::ui::SessionPump pump{control};
  lapsurgie::ui::PlotsPanel panel{control.config(), kWarningBandDeg};
  std::int64_t cycle = 0;

  Rig() {
    QObject::connect(&pump, &lapsurgie::ui::SessionPump::telemetryArrived, &panel,
                     &lapsurgie::ui::PlotsPanel::appendTelemetry);
    panel.show();  // a hidden panel does not draw
  }
  [[nodiscard]] double now() const { return static_cast<double>(cycle) * kLoopPeriod; }

  /// `seconds` of 1 kHz cycles, a pump tick every 33 records.
  void run(double seconds, const Generator& generator) {
    const auto cycles = static_cast<std::int64_t>(std::llround(seconds / kLoopPeriod));
    for (std::int64_t i = 0; i < cycles; ++i, ++cycle) {
      control.push(make_record(now(), generator(now())));
      if ((i + 1) % kRecordsPerTick == 0) pump.pumpOnce();
    }
    pump.pumpOnce();
  }

  [[nodiscard]] QLineSeries* series(const QString& name) const {
    (void)panel.pointCount(lapsurgie::teleop::Arm::left);  // draws what the redraw rate limit held back
    for (QChartView* view : panel.findChildren<QChartView*>()) {
      for (QAbstractSeries* series : view->chart()->series()) {
        if (series->objectName() == name) return qobject_cast<QLineSeries*>(series);
      }
    }
    return nullptr;
  }
  /// Every line of one quantity ("left.theta1", "left.theta1.run1", …).
  [[nodiscard]] std::vector<QLineSeries*> runs(const QString& name) const {
    (void)panel.pointCount(lapsurgie::teleop::Arm::left);  // draws what the redraw rate limit held back
    std::vector<QLineSeries*> found;
    for (QChartView* view : panel.findChildren<QChartView*>()) {
      for (QAbstractSeries* series : view->chart()->series()) {
        if (series->objectName() == name || series->objectName().startsWith(name + QStringLiteral(".run"))) {
          found.push_back(qobject_cast<QLineSeries*>(series));
        }
      }
    }
    return found;
  }
};

QList<QPointF> all_points(const std::vector<QLineSeries*>& lines) {
  QList<QPointF> points;
  for (QLineSeries* line : lines) points += line->points();
  return points;
}

}  // namespace

class PlotsTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void receivesDecimatedData() {
    Rig rig;
    QCOMPARE(rig.panel.pointCount(Arm::left), 0);
    rig.run(1.0, [](double) { return steady(10.0); });
    const int after_one_second = rig.panel.pointCount(Arm::left);
    QVERIFY2(after_one_second >= 95 && after_one_second <= 101, qPrintable(QString::number(after_one_second)));
    QCOMPARE(rig.panel.pointCount(Arm::right), after_one_second);

    rig.run(11.0, [](double) { return steady(10.0); });  // 12 000 records in all
    const int full = rig.panel.pointCount(Arm::left);
    QVERIFY2(full > after_one_second, qPrintable(QString::number(full)));
    QVERIFY2(full >= 990 && full <= kMaxPointsIn10s, qPrintable(QString::number(full)));
    const QList<QPointF> points = rig.series(QStringLiteral("left.theta1"))->points();
    QCOMPARE(points.size(), full);
    QVERIFY(points.front().x() >= -10.0 && points.back().x() <= 0.0);
    QVERIFY(points.back().x() > -0.02);  // the newest is "now"
    for (const QPointF& point : points) QCOMPARE(point.y(), 10.0);
  }

  void windowSlides() {
    Rig rig;
    rig.run(3.0, [](double) { return steady(10.0); });
    const int published_3s = rig.panel.pointCount(Arm::left);
    QVERIFY(published_3s >= 295);
    // The left arm stops publishing; its old points slide out as time goes on.
    const Generator left_silent = [](double) {
      auto arms = steady(10.0);
      arms[0].published = false;
      return arms;
    };
    rig.run(8.0, left_silent);  // now = 11 s: only the points of 1–3 s remain
    const int remaining = rig.panel.pointCount(Arm::left);
    QVERIFY2(remaining >= 195 && remaining <= 201, qPrintable(QString::number(remaining)));
    const QList<QPointF> points = rig.series(QStringLiteral("left.theta1"))->points();
    QVERIFY(points.front().x() >= -10.0);
    QVERIFY(points.back().x() <= -8.0 + 0.02);
    rig.run(3.0, left_silent);
    QCOMPARE(rig.panel.pointCount(Arm::left), 0);
    QVERIFY(rig.panel.pointCount(Arm::right) >= 990);
  }

  void decimationKeepsSpikes() {
    Rig rig;
    // One-cycle spikes: θ1 beyond the limit, θ2 across the warning band.
    rig.run(2.0, [](double t) {
      auto arms = steady(5.0);
      if (std::abs(t - 1.234) < 1e-9) arms[0].theta1_deg = 50.0;
      if (std::abs(t - 0.876) < 1e-9) arms[0].theta2_deg = -42.0;
      return arms;
    });
    const QList<QPointF> theta1 = all_points(rig.runs(QStringLiteral("left.theta1")));
    const QList<QPointF> theta2 = all_points(rig.runs(QStringLiteral("left.theta2")));
    QVERIFY(theta1.size() <= 201);
    const auto highest = std::max_element(theta1.begin(), theta1.end(),
                                          [](QPointF a, QPointF b) { return a.y() < b.y(); });
    QVERIFY(qFuzzyCompare(highest->y(), 50.0));
    QVERIFY(std::abs(highest->x() - (1.234 - rig.now() + kLoopPeriod)) < 0.011);
    const auto lowest = std::min_element(theta2.begin(), theta2.end(),
                                         [](QPointF a, QPointF b) { return a.y() < b.y(); });
    QVERIFY(qFuzzyCompare(lowest->y(), -42.0));
    QCOMPARE(std::count_if(theta1.begin(), theta1.end(), [](QPointF p) { return p.y() > 5.5; }), 1);
  }

  void gapSplitsTheLine() {
    Rig rig;
    const Generator publish_with_gap = [](double t) {
      auto arms = steady(10.0);
      arms[0].published = t < 1.0 || t >= 1.5;
      return arms;
    };
    rig.run(2.5, publish_with_gap);
    const std::vector<QLineSeries*> lines = rig.runs(QStringLiteral("left.theta1"));
    int non_empty = 0;
    for (QLineSeries* line : lines) non_empty += line->count() > 0 ? 1 : 0;
    QCOMPARE(non_empty, 2);
    const double now = rig.now() - kLoopPeriod;
    for (const QPointF& point : all_points(lines)) {
      const double t = point.x() + now;
      QVERIFY2(t < 1.0 || t >= 1.5 - 1e-9, qPrintable(QString::number(t)));
    }
    QCOMPARE(all_points(rig.runs(QStringLiteral("right.theta1"))).size(), rig.panel.pointCount(Arm::right));
  }

  void pauseFreezesAndResumeShowsNewest() {
    Rig rig;
    auto* pause = rig.panel.findChild<QPushButton*>(QStringLiteral("plots.pause"));
    QVERIFY(pause);
    QSignalSpy paused_spy(&rig.panel, &lapsurgie::ui::PlotsPanel::pausedChanged);
    rig.run(1.0, [](double) { return steady(10.0); });
    const int before = rig.panel.pointCount(Arm::left);
    const QList<QPointF> frozen = rig.series(QStringLiteral("left.theta1"))->points();

    QTest::mouseClick(pause, Qt::LeftButton);
    QVERIFY(rig.panel.paused());
    QCOMPARE(paused_spy.count(), 1);
    QCOMPARE(paused_spy.at(0).at(0).toBool(), true);
    QCOMPARE(pause->text(), QStringLiteral("Resume"));
    rig.run(1.0, [](double) { return steady(20.0); });
    QCOMPARE(rig.panel.pointCount(Arm::left), before);
    QCOMPARE(rig.series(QStringLiteral("left.theta1"))->points(), frozen);

    QTest::mouseClick(pause, Qt::LeftButton);
    QVERIFY(!rig.panel.paused());
    QCOMPARE(paused_spy.count(), 2);
    QCOMPARE(paused_spy.at(1).at(0).toBool(), false);
    QVERIFY(rig.panel.pointCount(Arm::left) >= before + 95);  // what came while paused
    QCOMPARE(rig.series(QStringLiteral("left.theta1"))->points().back().y(), 20.0);

    rig.panel.setPaused(false);  // no change, no signal
    QCOMPARE(paused_spy.count(), 2);
    rig.panel.setPaused(true);
    QVERIFY(pause->isChecked());
  }

  void hiddenPanelCatchesUpWhenShown() {
    Rig rig;
    rig.run(1.0, [](double) { return steady(10.0); });
    const int shown = rig.panel.pointCount(Arm::left);
    rig.panel.hide();
    rig.run(1.0, [](double) { return steady(20.0); });
    QCOMPARE(rig.panel.pointCount(Arm::left), shown);  // nothing drawn while hidden
    rig.panel.show();
    QVERIFY(rig.panel.pointCount(Arm::left) >= shown + 95);
    QCOMPARE(rig.series(QStringLiteral("left.theta1"))->points().back().y(), 20.0);
  }

  void warningBandMovesWarningLines() {
    Rig rig;
    const double limit_deg = qRadiansToDegrees(rig.control.config().arm(Arm::right).profile.theta_max);
    for (const QString& arm : {QStringLiteral("left"), QStringLiteral("right")}) {
      QLineSeries* upper = rig.series(arm + QStringLiteral(".warning.upper"));
      QLineSeries* lower = rig.series(arm + QStringLiteral(".warning.lower"));
      QVERIFY(upper && lower);
      QCOMPARE(upper->at(0).y(), kWarningBandDeg);
      QCOMPARE(lower->at(1).y(), -kWarningBandDeg);
      QCOMPARE(rig.series(arm + QStringLiteral(".limit.upper"))->at(0).y(), limit_deg);
      QCOMPARE(rig.series(arm + QStringLiteral(".limit.lower"))->at(1).y(), -limit_deg);
    }
    rig.panel.setWarningBand(30.0);
    QCOMPARE(rig.panel.warningBand(), 30.0);
    for (const QString& arm : {QStringLiteral("left"), QStringLiteral("right")}) {
      QLineSeries* upper = rig.series(arm + QStringLiteral(".warning.upper"));
      QCOMPARE(upper->points(), (QList<QPointF>{{-10.0, 30.0}, {0.0, 30.0}}));
      QCOMPARE(rig.series(arm + QStringLiteral(".warning.lower"))->points(),
               (QList<QPointF>{{-10.0, -30.0}, {0.0, -30.0}}));
      QVERIFY(upper->name().contains(QStringLiteral("30")));
      QCOMPARE(rig.series(arm + QStringLiteral(".limit.upper"))->at(0).y(), limit_deg);
    }
  }

  void csvExportWritesTheWindow() {
    Rig rig;
    // Three 10 ms buckets, records in the middle of each millisecond: the left
    // arm publishes in all, with a θ1 spike in the second; the right one only
    // in the second.
    rig.cycle = 0;
    for (int bucket = 0; bucket < 3; ++bucket) {
      for (int j = 0; j < 10; ++j) {
        const double t = bucket * 0.010 + j * 0.001 + 0.0005;
        std::array<ArmSample, 2> arms{ArmSample{true, 10.0, -20.0, 100.0}, ArmSample{false}};
        if (bucket == 1 && j == 4) arms[0].theta1_deg = 44.5;
        if (bucket == 1) arms[1] = ArmSample{true, -3.0, 4.0, 75.5};
        rig.control.push(make_record(t, arms));
      }
      rig.pump.pumpOnce();
    }
    const QString path = lapsurgie::gui_test::artifacts_dir() + QStringLiteral("/plots.csv");
    QString error;
    QVERIFY2(rig.panel.exportCsv(path, &error), qPrintable(error));
    QFile file(path);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QStringList lines = QString::fromUtf8(file.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), 4);
    QCOMPARE(lines[0], QStringLiteral("t_s,left_theta1_deg,left_theta2_deg,left_insertion_mm,"
                                      "right_theta1_deg,right_theta2_deg,right_insertion_mm"));
    const std::array<std::array<double, 4>, 3> left{{{0.0005, 10.0, -20.0, 100.0},
                                                     {0.0105, 44.5, -20.0, 100.0},
                                                     {0.0205, 10.0, -20.0, 100.0}}};
    for (int row = 0; row < 3; ++row) {
      const QStringList cells = lines[row + 1].split(QLatin1Char(','));
      QCOMPARE(cells.size(), 7);
      for (int c = 0; c < 4; ++c) QCOMPARE(cells[c].toDouble(), left[row][c]);
      if (row == 1) {
        QCOMPARE(cells[4].toDouble(), -3.0);
        QCOMPARE(cells[5].toDouble(), 4.0);
        QCOMPARE(cells[6].toDouble(), 75.5);
      } else {
        QVERIFY(cells[4].isEmpty() && cells[5].isEmpty() && cells[6].isEmpty());
      }
    }

    const QString bad_path = lapsurgie::gui_test::artifacts_dir() + QStringLiteral("/no-such-dir/plots.csv");
    error.clear();
    QVERIFY(!rig.panel.exportCsv(bad_path, &error));
    QVERIFY2(error.contains(QStringLiteral("no-such-dir")), qPrintable(error));
  }

  void pngExportWritesTheCharts() {
    Rig rig;
    rig.panel.resize(900, 700);
    QVERIFY(QTest::qWaitForWindowExposed(&rig.panel));
    rig.run(2.0, [](double t) { return steady(30.0 * std::sin(t)); });
    auto* charts = rig.panel.findChild<QWidget*>(QStringLiteral("plots.charts"));
    QVERIFY(charts);
    const QString path = lapsurgie::gui_test::artifacts_dir() + QStringLiteral("/plots.png");
    QFile::remove(path);
    QString error;
    QVERIFY2(rig.panel.exportPng(path, &error), qPrintable(error));
    QImage image;
    QVERIFY(image.load(path));
    QCOMPARE(image.size(), charts->size() * charts->devicePixelRatio());
    QVERIFY(image.width() >= 800);

    error.clear();
    QVERIFY(!rig.panel.exportPng(lapsurgie::gui_test::artifacts_dir() + QStringLiteral("/no-such-dir/p.png"), &error));
    QVERIFY2(error.contains(QStringLiteral("no-such-dir")), qPrintable(error));
  }
};

LAPSURGIE_GUI_TEST(PlotsTest)
#include "test_plots.moc"
