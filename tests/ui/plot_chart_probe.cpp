#include "plot_chart_probe.hpp"

#include <QFontMetricsF>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QGraphicsTextItem>
#include <QLegend>
#include <QTest>
#include <algorithm>
#include <array>
#include <cmath>

namespace lapsurgie::gui_test::plots {
namespace {

// QtCharts pads each axis label by 4 px on both sides (chartaxiselement_p.h),
// and an axis title by 2 px.
constexpr qreal kLabelPadding = 4.0;
constexpr qreal kTitlePadding = 2.0;

QValueAxis* axis_at(QChart& chart, Qt::Alignment alignment) {
  for (QAbstractAxis* axis : chart.axes()) {
    if (axis->alignment() == alignment) return qobject_cast<QValueAxis*>(axis);
  }
  return nullptr;
}

struct AxisFigures {
  double min = 0.0;
  double max = 0.0;
  double step = 0.0;
  std::size_t ticks = 0;
  qreal spacing = 0.0;        ///< px between neighbouring ticks
  qreal widest = 0.0;         ///< px, widest label
  qreal label_height = 0.0;   ///< px
  qreal title_length = 0.0;   ///< px along the axis
  qreal title_height = 0.0;   ///< px across it
};

AxisFigures measure(const QValueAxis& axis, qreal axis_pixels) {
  AxisFigures figures;
  const std::vector<double> ticks = tick_values(axis);
  const QFontMetricsF labels(axis.labelsFont());
  const QFontMetricsF title(axis.titleFont());
  figures.min = axis.min();
  figures.max = axis.max();
  figures.ticks = ticks.size();
  if (ticks.size() >= 2) figures.step = ticks[1] - ticks[0];
  if (ticks.size() >= 2) figures.spacing = axis_pixels * (ticks[1] - ticks[0]) / (axis.max() - axis.min());
  for (double tick : ticks) figures.widest = std::max(figures.widest, labels.horizontalAdvance(tick_label(axis, tick)));
  figures.label_height = labels.height();
  figures.title_length = title.horizontalAdvance(axis.titleText());
  figures.title_height = title.height();
  return figures;
}

QString describe(const char* name, const AxisFigures& f) {
  return QStringLiteral("%1 %2…%3 step %4: %5 ticks %6 px apart, labels %7×%8 px, title %9 px")
      .arg(QLatin1String(name))
      .arg(f.min)
      .arg(f.max)
      .arg(f.step)
      .arg(f.ticks)
      .arg(f.spacing, 0, 'f', 1)
      .arg(f.widest, 0, 'f', 0)
      .arg(f.label_height, 0, 'f', 0)
      .arg(f.title_length, 0, 'f', 0);
}

struct Level {
  const char* name;
  double deg;
  const char* word;
};

}  // namespace

void check_level_labels(const ChartProbe& probe, const QString& arm, double limit_deg, double warning_deg) {
  const std::array<Level, 4> levels{{{"limit.upper", limit_deg, "limit"},
                                     {"limit.lower", -limit_deg, "limit"},
                                     {"warning.upper", warning_deg, "warn"},
                                     {"warning.lower", -warning_deg, "warn"}}};
  std::vector<QRectF> rects;
  for (const Level& level : levels) {
    const QString name = arm + QLatin1Char('.') + QLatin1String(level.name);
    const auto* label = static_cast<QGraphicsSimpleTextItem*>(probe.item(name + QStringLiteral(".label")));
    QVERIFY2(label, qPrintable(name));
    QVERIFY2(label->isVisible(), qPrintable(name));
    const QString text = label->text();
    QVERIFY2(text.contains(QString::number(std::lround(level.deg)) + QStringLiteral("°")) &&
                 text.contains(QLatin1String(level.word)),
             qPrintable(text));
    const QRectF rect = label->sceneBoundingRect();
    QVERIFY2(probe.plot_area_scene().contains(rect) && probe.chart_scene().contains(rect), qPrintable(name));
    const qreal line_y =
        probe.chart->mapToScene(probe.chart->mapToPosition(QPointF(0.0, level.deg), probe.series(name))).y();
    const qreal off = std::min(std::abs(rect.bottom() - line_y), std::abs(rect.top() - line_y));
    QVERIFY2(off <= 2.0, qPrintable(QStringLiteral("%1: %2 px from its line").arg(name).arg(off)));
    for (const QRectF& other : rects) QVERIFY2(!other.intersects(rect), qPrintable(name + QStringLiteral(" overlaps")));
    rects.push_back(rect);
  }
}

void check_legend(const ChartProbe& probe, const QString& arm) {
  QGraphicsItem* legend = probe.item(arm + QStringLiteral(".legend"));
  QGraphicsItem* title = probe.item(arm + QStringLiteral(".title"));
  QVERIFY(legend && title && legend->isVisible() && title->isVisible());
  QStringList names;
  for (QGraphicsItem* child : legend->childItems()) {
    if (auto* text = qgraphicsitem_cast<QGraphicsSimpleTextItem*>(child)) names << text->text();
  }
  QCOMPARE(names, (QStringList{QStringLiteral("θ1"), QStringLiteral("θ2"), QStringLiteral("insertion")}));
  const QRectF rect = legend->sceneBoundingRect();
  QVERIFY2(!rect.intersects(probe.plot_area_scene()), "the legend overlaps the plot area");
  QVERIFY(probe.chart_scene().contains(rect));
  QVERIFY(!rect.intersects(title->sceneBoundingRect()));
  QVERIFY(!probe.chart->legend()->isVisible());  // QtCharts' own would take a row of the height
}


ChartProbe::ChartProbe(QChartView* chart_view)
    : view(chart_view),
      chart(chart_view->chart()),
      x_axis(axis_at(*chart, Qt::AlignBottom)),
      theta_axis(axis_at(*chart, Qt::AlignLeft)),
      insertion_axis(axis_at(*chart, Qt::AlignRight)) {}

QAbstractSeries* ChartProbe::series(const QString& name) const {
  for (QAbstractSeries* candidate : chart->series()) {
    if (candidate->objectName() == name) return candidate;
  }
  return nullptr;
}

QGraphicsItem* ChartProbe::item(const QString& name) const {
  for (QGraphicsItem* candidate : chart->scene()->items()) {
    if (candidate->data(0).toString() == name) return candidate;
  }
  return nullptr;
}

QPoint ChartProbe::to_viewport(QPointF chart_pos) const {
  return view->mapFromScene(chart->mapToScene(chart_pos));
}

QStringList ChartProbe::visible_axis_texts() const {
  QStringList texts;
  for (QGraphicsItem* candidate : chart->scene()->items()) {
    const auto* text = qgraphicsitem_cast<QGraphicsTextItem*>(candidate);
    if (text && text->isVisible() && !text->toPlainText().isEmpty()) texts << text->toPlainText();
  }
  return texts;
}

std::vector<double> tick_values(const QValueAxis& axis) {
  std::vector<double> ticks;
  if (axis.tickType() == QValueAxis::TicksFixed) {
    for (int i = 0; i < axis.tickCount(); ++i) {
      ticks.push_back(axis.min() + (axis.max() - axis.min()) * i / (axis.tickCount() - 1));
    }
    return ticks;
  }
  // As QtCharts does: from the first multiple of the interval past the anchor.
  const double interval = axis.tickInterval();
  const double first = axis.tickAnchor() - std::floor((axis.tickAnchor() - axis.min()) / interval) * interval;
  for (double value = first; value <= axis.max(); value += interval) ticks.push_back(value);
  return ticks;
}

QString tick_label(const QValueAxis& axis, double value) {
  return QString::asprintf(axis.labelFormat().toLatin1().constData(), value);
}

QStringList elision_problems(const ChartProbe& probe, QString* report) {
  QStringList problems;
  const QRectF plot = probe.chart->plotArea();
  const QRectF chart = probe.chart->rect();
  if (!probe.x_axis || !probe.theta_axis || !probe.insertion_axis) return {QStringLiteral("an axis is missing")};

  const AxisFigures x = measure(*probe.x_axis, plot.width());
  const AxisFigures theta = measure(*probe.theta_axis, plot.height());
  const AxisFigures insertion = measure(*probe.insertion_axis, plot.height());
  if (report) {
    *report = QStringLiteral("chart %1×%2, plot area %3×%4 at (%5, %6); %7; %8; %9")
                  .arg(chart.width())
                  .arg(chart.height())
                  .arg(plot.width())
                  .arg(plot.height())
                  .arg(plot.left())
                  .arg(plot.top())
                  .arg(describe("x", x), describe("θ", theta), describe("insertion", insertion));
  }

  // Horizontal: each label fits between its neighbours, the title along the plot area.
  if (x.ticks < 2) problems << QStringLiteral("x: %1 ticks").arg(x.ticks);
  if (x.spacing < x.widest + 2.0 * kLabelPadding) {
    problems << QStringLiteral("x: labels %1 px wide, ticks %2 px apart").arg(x.widest).arg(x.spacing);
  }
  if (x.title_length > plot.width()) problems << QStringLiteral("x: title longer than the plot area");
  const qreal below = chart.bottom() - plot.bottom();
  if (below < x.label_height + x.title_height + kLabelPadding + 2.0 * kTitlePadding) {
    problems << QStringLiteral("x: %1 px below the plot area for labels and title").arg(below);
  }

  // Vertical: labels as high as the spacing allows, margins wide enough, title along the plot area.
  const auto vertical = [&](const char* name, const AxisFigures& f, qreal margin) {
    if (f.ticks < 2) problems << QStringLiteral("%1: %2 ticks").arg(QLatin1String(name)).arg(f.ticks);
    if (f.spacing < f.label_height + 2.0 * kLabelPadding) {
      problems << QStringLiteral("%1: labels %2 px high, ticks %3 px apart")
                      .arg(QLatin1String(name))
                      .arg(f.label_height)
                      .arg(f.spacing);
    }
    if (margin < f.widest + kLabelPadding + f.title_height + 2.0 * kTitlePadding) {
      problems << QStringLiteral("%1: margin %2 px for labels %3 px and title %4 px")
                      .arg(QLatin1String(name))
                      .arg(margin)
                      .arg(f.widest)
                      .arg(f.title_height);
    }
    if (f.title_length > plot.height()) {
      problems << QStringLiteral("%1: title %2 px, plot area %3 px high")
                      .arg(QLatin1String(name))
                      .arg(f.title_length)
                      .arg(plot.height());
    }
  };
  vertical("θ", theta, plot.left() - chart.left());
  vertical("insertion", insertion, chart.right() - plot.right());

  // What QtCharts drew: every label and title in full ("..." where it elided).
  const QStringList drawn = probe.visible_axis_texts();
  for (const QString& text : drawn) {
    if (text.contains(QStringLiteral("...")) || text.contains(QChar(0x2026))) problems << QStringLiteral("elided: ") + text;
  }
  for (const QValueAxis* axis : {probe.x_axis, probe.theta_axis, probe.insertion_axis}) {
    QStringList expected{axis->titleText()};
    for (double tick : tick_values(*axis)) expected << tick_label(*axis, tick);
    for (const QString& text : expected) {
      if (!drawn.contains(text)) problems << QStringLiteral("not drawn: ") + text;
    }
  }
  return problems;
}

bool resize_charts(QWidget& panel, const QWidget& chart, QSize target) {
  for (int attempt = 0; attempt < 5 && chart.size() != target; ++attempt) {
    const QSize off = chart.size() - target;
    panel.resize(panel.width() - 2 * off.width(), panel.height() - off.height());
    (void)QTest::qWaitFor([&] { return chart.size() != target + off; }, 1000);
  }
  return chart.size() == target;
}

int ink(const QImage& image, const QRect& rect, const QColor& background) {
  int count = 0;
  const QRect inside = rect.intersected(image.rect());
  for (int y = inside.top(); y <= inside.bottom(); ++y) {
    for (int x = inside.left(); x <= inside.right(); ++x) {
      const QColor pixel = image.pixelColor(x, y);
      if (std::abs(pixel.red() - background.red()) > 40 || std::abs(pixel.green() - background.green()) > 40 ||
          std::abs(pixel.blue() - background.blue()) > 40) {
        ++count;
      }
    }
  }
  return count;
}

}  // namespace lapsurgie::gui_test::plots
