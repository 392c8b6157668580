#pragma once
// Reads an arm's live chart from outside, as a reader sees it: QtCharts'
// public API (plot area, axes, their fonts and ticks) and the scene's items,
// the chart's own ones found by QGraphicsItem::data(0) ("left.limit.upper.label",
// "left.legend", "left.hover.text", …; ui/src/plot_labels.hpp).
#include <QChart>
#include <QChartView>
#include <QGraphicsItem>
#include <QImage>
#include <QRectF>
#include <QStringList>
#include <QValueAxis>
#include <vector>

namespace lapsurgie::gui_test::plots {

struct ChartProbe {
  explicit ChartProbe(QChartView* view);

  [[nodiscard]] QGraphicsItem* item(const QString& name) const;
  [[nodiscard]] QAbstractSeries* series(const QString& object_name) const;
  /// In the view's viewport coordinates (what QTest::mouseMove takes).
  [[nodiscard]] QPoint to_viewport(QPointF chart_pos) const;
  [[nodiscard]] QRectF scene_rect(const QGraphicsItem& item) const { return item.sceneBoundingRect(); }
  [[nodiscard]] QRectF plot_area_scene() const { return chart->mapRectToScene(chart->plotArea()); }
  [[nodiscard]] QRectF chart_scene() const { return chart->mapRectToScene(chart->rect()); }
  /// The texts of the visible axis labels and titles (QGraphicsTextItem).
  [[nodiscard]] QStringList visible_axis_texts() const;

  QChartView* view;
  QChart* chart;
  QValueAxis* x_axis = nullptr;
  QValueAxis* theta_axis = nullptr;      ///< left
  QValueAxis* insertion_axis = nullptr;  ///< right
};

/// The values at which the axis draws ticks (TicksDynamic or TicksFixed).
std::vector<double> tick_values(const QValueAxis& axis);
/// A tick's label as the axis formats it (its labelFormat, C printf).
QString tick_label(const QValueAxis& axis, double value);

/// Everything that would elide a tick label or an axis title, measured with
/// QFontMetrics of the axis fonts against the plot area; empty if none.
/// `report` gets the measured sizes, one line.
QStringList elision_problems(const ChartProbe& probe, QString* report = nullptr);

/// The four level labels ("<arm>.limit.upper.label", …): shown, with their
/// value and meaning, inside the plot area, at their line, not overlapping.
void check_level_labels(const ChartProbe& probe, const QString& arm, double limit_deg, double warning_deg);
/// The legend: θ1, θ2, insertion only, above the plot area, beside the title;
/// QtCharts' own legend hidden.
void check_legend(const ChartProbe& probe, const QString& arm);

/// Resizes `panel` until its first chart is `target` (both charts share the
/// width); false if it does not get there.
bool resize_charts(QWidget& panel, const QWidget& chart, QSize target);

/// Pixels of `image` in `rect` that differ from `background` (any channel by > 40).
int ink(const QImage& image, const QRect& rect, const QColor& background);

}  // namespace lapsurgie::gui_test::plots
