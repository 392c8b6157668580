// The live θ plots fed like the console feeds them: records in the loop's
// real ring (RecordingControl), handed over by SessionPump::pumpOnce() in
// batches of ~33 records (1 kHz loop, 30 Hz GUI), checked on the charts'
// series themselves; and what a reader sees of them (plot_chart_probe.hpp):
// labels that fit, labelled level lines, the legend, the hover read-out, the
// PNG export.
#include <QFile>
#include <QGraphicsLineItem>
#include <QGraphicsSimpleTextItem>
#include <QImage>
#include <QPushButton>
#include <QSignalSpy>
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "gui_test_registry.hpp"
#include "plot_chart_probe.hpp"
#include "plot_test_rig.hpp"

using namespace lapsurgie::gui_test::plots;  // the tests' own helpers

namespace {

// θ1 changes ~0.2° per 10 ms bucket at the middle of the window: a value read
// one bucket off does not format the same.
std::array<ArmSample, 2> wave(double t) {
  const double theta1 = 30.0 * std::sin(0.2 * std::numbers::pi * t);
  const ArmSample arm{true, theta1, -0.5 * theta1, 110.0 + 30.0 * std::sin(0.3 * t)};
  return {arm, arm};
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

  // At the panel's default size, at 420×260 per chart and at the charts'
  // minimum: no tick label or axis title elided, the level lines labelled,
  // the legend clear of the plot area.
  void readableAtEverySize_data() {
    QTest::addColumn<QString>("size");
    QTest::newRow("default") << QStringLiteral("default");
    QTest::newRow("420x260") << QStringLiteral("small");
    QTest::newRow("minimum") << QStringLiteral("minimum");
  }

  void readableAtEverySize() {
    QFETCH(QString, size);
    Rig rig;
    rig.panel.resize(rig.panel.sizeHint());
    QVERIFY(QTest::qWaitForWindowExposed(&rig.panel));
    rig.run(3.0, wave);
    (void)rig.panel.pointCount(Arm::left);  // draws what the redraw rate limit held back
    const std::vector<QChartView*> views = chart_views(rig.panel);
    QVERIFY(views[0] && views[1]);
    if (size != QLatin1String("default")) {
      const QSize target = size == QLatin1String("small") ? QSize(420, 260) : views[0]->minimumSizeHint();
      QVERIFY2(resize_charts(rig.panel, *views[0], target),
               qPrintable(QStringLiteral("%1×%2").arg(views[0]->width()).arg(views[0]->height())));
    }
    for (QChartView* view : views) {
      const ChartProbe probe(view);
      QString report;
      QTRY_VERIFY2(elision_problems(probe, &report).isEmpty(), qPrintable(elision_problems(probe).join(QStringLiteral("; "))));
      qInfo("%s %s: %s", qPrintable(size), qPrintable(view->objectName()), qPrintable(report));
      const auto rect_of = [&](const char* name) {
        const QGraphicsItem* item = probe.item(view->objectName().section(QLatin1Char('.'), 1) + QLatin1String(name));
        const QRectF r = item ? item->sceneBoundingRect() : QRectF();
        return QStringLiteral("%1 %2×%3 at (%4, %5)").arg(QLatin1String(name)).arg(r.width()).arg(r.height()).arg(r.left()).arg(r.top());
      };
      qInfo("  %s; %s; %s", qPrintable(rect_of(".title")), qPrintable(rect_of(".legend")),
            qPrintable(rect_of(".limit.upper.label")));
      const QString arm = view->objectName().section(QLatin1Char('.'), 1);
      const Arm side = arm == QLatin1String("left") ? Arm::left : Arm::right;
      check_level_labels(probe, arm, qRadiansToDegrees(rig.control.config().arm(side).profile.theta_max),
                         kWarningBandDeg);
      if (QTest::currentTestFailed()) return;
      check_legend(probe, arm);
      if (QTest::currentTestFailed()) return;
    }
    // For a person to look at.
    rig.panel.findChild<QWidget*>(QStringLiteral("plots.charts"))
        ->grab()
        .save(lapsurgie::gui_test::artifacts_dir() + QStringLiteral("/plots-%1.png").arg(size));
  }

  void hoverShowsTheValuesAtTheCursor() {
    Rig rig;
    rig.panel.resize(rig.panel.sizeHint());
    QVERIFY(QTest::qWaitForWindowExposed(&rig.panel));
    rig.run(10.5, wave);
    (void)rig.panel.pointCount(Arm::left);
    const ChartProbe probe(chart_views(rig.panel)[0]);
    auto* text = static_cast<QGraphicsSimpleTextItem*>(probe.item(QStringLiteral("left.hover.text")));
    QGraphicsItem* line = probe.item(QStringLiteral("left.hover.line"));
    QVERIFY(text && line);
    QVERIFY(!text->isVisible());

    const QPointF middle = probe.chart->plotArea().center();
    QTest::mouseMove(probe.view->viewport(), probe.to_viewport(middle));
    QTRY_VERIFY(text->isVisible());
    // The drawn θ1 point nearest the cursor's time, as the UI writes degrees.
    QLineSeries* theta1 = rig.series(QStringLiteral("left.theta1"));
    const double t = probe.chart->mapToValue(probe.chart->mapFromScene(probe.view->mapToScene(
                                                 probe.to_viewport(middle))),
                                             theta1)
                         .x();
    const QList<QPointF> points = all_points(rig.runs(QStringLiteral("left.theta1")));
    QVERIFY(!points.isEmpty());
    const QPointF nearest = *std::min_element(points.begin(), points.end(), [t](QPointF a, QPointF b) {
      return std::abs(a.x() - t) < std::abs(b.x() - t);
    });
    const QString expected = QStringLiteral("θ1 ") + probe.view->locale().toString(nearest.y(), 'f', 1) + QStringLiteral("°");
    QVERIFY2(text->text().contains(expected), qPrintable(text->text() + QStringLiteral(" | expected ") + expected));
    QVERIFY(text->text().contains(QStringLiteral("θ2 ")) && text->text().contains(QStringLiteral(" mm")));
    probe.view->grab().save(lapsurgie::gui_test::artifacts_dir() + QStringLiteral("/plots-hover.png"));
    const qreal line_x = line->mapToScene(static_cast<QGraphicsLineItem*>(line)->line().p1()).x();
    const qreal point_x = probe.chart->mapToScene(probe.chart->mapToPosition(nearest, theta1)).x();
    QVERIFY2(std::abs(line_x - point_x) <= 1.0, qPrintable(QStringLiteral("%1 vs %2").arg(line_x).arg(point_x)));

    // Below the plot area (on the time axis) and out of the chart: hidden.
    QTest::mouseMove(probe.view->viewport(), probe.to_viewport({middle.x(), probe.chart->plotArea().bottom() + 4.0}));
    QTRY_VERIFY(!text->isVisible());
    QTest::mouseMove(probe.view->viewport(), probe.to_viewport(middle));
    QTRY_VERIFY(text->isVisible());
    QEvent leave(QEvent::Leave);
    QCoreApplication::sendEvent(probe.view->viewport(), &leave);
    QTRY_VERIFY(!text->isVisible() && !line->isVisible());
  }

  // A window too small for its minimum squeezes the charts (the splitter
  // does): the chart settles (a range that changes the plot area does not
  // start another round of fitting for ever) and hides what has no room.
  void squeezedChartSettles() {
    Rig rig;
    rig.panel.resize(rig.panel.sizeHint());
    QVERIFY(QTest::qWaitForWindowExposed(&rig.panel));
    rig.run(1.0, wave);
    (void)rig.panel.pointCount(Arm::left);
    QChartView* view = chart_views(rig.panel)[0];
    const ChartProbe probe(view);
    for (QChartView* chart : chart_views(rig.panel)) chart->setMinimumSize(1, 1);
    for (int height = 300; height >= 120; height -= 9) {
      rig.panel.resize(2 * (height + 60), height);
      QCoreApplication::processEvents();
      QVERIFY2(probe.theta_axis->max() <= 1.5 * 45.0 + 5.0, qPrintable(QString::number(probe.theta_axis->max())));
      for (const char* name : {"limit.upper", "limit.lower", "warning.upper", "warning.lower"}) {
        QGraphicsItem* label = probe.item(QStringLiteral("left.%1.label").arg(QLatin1String(name)));
        QVERIFY(label);
        QVERIFY2(!label->isVisible() || probe.plot_area_scene().contains(label->sceneBoundingRect()),
                 qPrintable(QStringLiteral("%1 at %2 px").arg(QLatin1String(name)).arg(height)));
      }
    }
  }

  void pngExportHasTheLabels() {
    Rig rig;
    rig.panel.resize(rig.panel.sizeHint());
    QVERIFY(QTest::qWaitForWindowExposed(&rig.panel));
    rig.run(3.0, wave);
    auto* charts = rig.panel.findChild<QWidget*>(QStringLiteral("plots.charts"));
    QVERIFY(charts);
    const QString path = lapsurgie::gui_test::artifacts_dir() + QStringLiteral("/plots-labels.png");
    QFile::remove(path);
    QString error;
    QVERIFY2(rig.panel.exportPng(path, &error), qPrintable(error));
    QImage exported;
    QVERIFY(exported.load(path));
    QCOMPARE(exported.size(), charts->grab().toImage().size());
    const qreal ratio = charts->devicePixelRatioF();
    for (QChartView* view : chart_views(rig.panel)) {
      const ChartProbe probe(view);
      const QString arm = view->objectName().section(QLatin1Char('.'), 1);
      // The chart's corner: nothing is drawn there.
      const QPoint corner = view->viewport()->mapTo(charts, QPoint(1, 1));
      const QColor background = exported.pixelColor((QPointF(corner) * ratio).toPoint());
      for (const char* name : {"title", "legend", "limit.upper.label", "limit.lower.label", "warning.upper.label",
                               "warning.lower.label"}) {
        QGraphicsItem* item = probe.item(arm + QLatin1Char('.') + QLatin1String(name));
        QVERIFY2(item, name);
        const QRect in_view = view->mapFromScene(item->sceneBoundingRect()).boundingRect();
        const QRect in_charts(view->viewport()->mapTo(charts, in_view.topLeft()), in_view.size());
        const QRect pixels = QRectF(QPointF(in_charts.topLeft()) * ratio, QSizeF(in_charts.size()) * ratio).toAlignedRect();
        // The same place drawn without the item: the export must hold more ink.
        item->setVisible(false);
        const QImage without = charts->grab().toImage();
        item->setVisible(true);
        const int with_item = ink(exported, pixels, background);
        const int without_item = ink(without, pixels, background);
        QVERIFY2(with_item > without_item + pixels.width(),
                 qPrintable(QStringLiteral("%1.%2: %3 vs %4 px").arg(arm, QLatin1String(name)).arg(with_item).arg(without_item)));
      }
    }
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
