#pragma once
// The values under the mouse in an arm's chart: a vertical line at the drawn
// sample nearest the cursor's time, and a box with that time (s before now)
// and θ1, θ2 (°) and insertion (mm), formatted as the arm columns format
// them. Drawn into the chart (so an export taken while hovering has it too);
// items named by QGraphicsItem::data(kItemName) "<arm>.hover.line" and
// "<arm>.hover.text".

#include <QFont>
#include <QLocale>
#include <QPointF>
#include <QString>
#include <optional>
#include <vector>

#include "plot_window.hpp"

class QChart;
class QGraphicsLineItem;
class QGraphicsRectItem;
class QGraphicsSimpleTextItem;
class QLineSeries;

namespace lapsurgie::ui::detail {

class ChartHover {
 public:
  /// `x_reference`: a series on the chart's time axis, to map pixels to time.
  ChartHover(QChart& chart, QLineSeries& x_reference, const QString& key);

  void set_font(const QFont& font);
  void set_locale(const QLocale& locale) { locale_ = locale; }
  /// What the chart draws now (its runs, oldest first; x = t − now); a point
  /// farther than `max_gap` (s) from the cursor's time is not "at" it (the
  /// arm did not publish there). Moved in: the chart has no more use for them.
  void set_data(std::vector<PlotWindow::Segment> runs, double now, double max_gap);

  /// The cursor at `chart_pos` (chart coordinates): shown if inside the plot
  /// area, hidden otherwise. Kept, so that new data and a new layout update it.
  void move_to(QPointF chart_pos);
  /// The cursor left the chart.
  void leave();
  /// Redraws at the kept cursor position (after new data or a new layout).
  void refresh();

 private:
  [[nodiscard]] const PlotWindow::TimedPoint* nearest(double t) const;
  void show(qreal chart_x);
  void hide();

  QChart& chart_;
  QLineSeries& x_reference_;
  QGraphicsLineItem* line_;
  QGraphicsRectItem* box_;
  QGraphicsSimpleTextItem* text_;
  QLocale locale_;
  std::vector<PlotWindow::Segment> runs_;
  double now_ = 0.0;
  double max_gap_ = 0.0;
  std::optional<qreal> cursor_x_;
};

}  // namespace lapsurgie::ui::detail
