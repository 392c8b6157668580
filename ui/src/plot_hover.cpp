#include "plot_hover.hpp"

#include <QBrush>
#include <QChart>
#include <QCoreApplication>
#include <QFontMetricsF>
#include <QGraphicsLineItem>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QLineSeries>
#include <QPen>
#include <QtMath>
#include <algorithm>
#include <cmath>

#include "display_format.hpp"
#include "plot_labels.hpp"

namespace lapsurgie::ui::detail {
namespace {

constexpr qreal kHoverZ = 60.0;    ///< above the level labels
constexpr qreal kPadding = 0.25;   ///< box padding and offset from the line, in font heights
const QColor kCursorColour{0x40, 0x40, 0x40};

}  // namespace

ChartHover::ChartHover(QChart& chart, QLineSeries& x_reference, const QString& key)
    : chart_(chart),
      x_reference_(x_reference),
      line_(new QGraphicsLineItem(&chart)),
      box_(new QGraphicsRectItem(&chart)),
      text_(new QGraphicsSimpleTextItem(box_)) {
  QPen pen(kCursorColour, 1, Qt::DashLine);
  pen.setCosmetic(true);
  line_->setPen(pen);
  line_->setData(kItemName, key + QStringLiteral(".hover.line"));
  line_->setZValue(kHoverZ);
  // Opaque enough to read over the lines, light enough to see them through.
  box_->setBrush(QColor(255, 255, 255, 230));
  box_->setPen(QPen(kCursorColour, 0));
  box_->setZValue(kHoverZ);
  text_->setData(kItemName, key + QStringLiteral(".hover.text"));
  hide();
}

void ChartHover::set_font(const QFont& font) {
  text_->setFont(font);
  refresh();
}

void ChartHover::set_data(std::vector<PlotWindow::Segment> runs, double now, double max_gap) {
  runs_ = std::move(runs);
  now_ = now;
  max_gap_ = max_gap;
  refresh();
}

void ChartHover::move_to(QPointF chart_pos) {
  if (chart_.plotArea().contains(chart_pos)) {
    cursor_x_ = chart_pos.x();
  } else {
    cursor_x_.reset();
  }
  refresh();
}

void ChartHover::leave() {
  cursor_x_.reset();
  hide();
}

void ChartHover::refresh() {
  if (cursor_x_) {
    show(*cursor_x_);
  } else {
    hide();
  }
}

const PlotWindow::TimedPoint* ChartHover::nearest(double t) const {
  const PlotWindow::TimedPoint* best = nullptr;
  const auto consider = [&](const PlotWindow::TimedPoint& point) {
    if (!best || std::abs(point.t - t) < std::abs(best->t - t)) best = &point;
  };
  for (const PlotWindow::Segment& run : runs_) {
    const auto after = std::lower_bound(run.begin(), run.end(), t,
                                        [](const PlotWindow::TimedPoint& point, double time) { return point.t < time; });
    if (after != run.end()) consider(*after);
    if (after != run.begin()) consider(*(after - 1));
  }
  return best && std::abs(best->t - t) <= max_gap_ ? best : nullptr;
}

void ChartHover::show(qreal chart_x) {
  const QRectF plot = chart_.plotArea();
  if (plot.isEmpty() || chart_x < plot.left() || chart_x > plot.right()) {
    hide();
    return;
  }
  const double x = chart_.mapToValue(QPointF(chart_x, plot.center().y()), &x_reference_).x();
  const PlotWindow::TimedPoint* point = nearest(now_ + x);
  qreal line_x = chart_x;
  if (point) {
    // The line at the point whose values are written, not at the raw cursor;
    // the values as the chart draws them (degrees and mm only here, at the UI).
    const double point_x = point->t - now_;
    line_x = chart_.mapToPosition(QPointF(point_x, 0.0), &x_reference_).x();
    text_->setText(QStringLiteral("t %1 s\nθ1 %2°\nθ2 %3°\nins. %4 mm")
                       .arg(fixed(locale_, point_x, 2), fixed(locale_, qRadiansToDegrees(point->value.theta1), 1),
                            fixed(locale_, qRadiansToDegrees(point->value.theta2), 1),
                            fixed(locale_, point->value.insertion * 1000.0, 1)));
  } else {
    text_->setText(
        QStringLiteral("t %1 s\n%2").arg(fixed(locale_, x, 2), QCoreApplication::translate("ChartHover", "no data")));
  }
  line_->setLine(line_x, plot.top(), line_x, plot.bottom());

  const qreal pad = QFontMetricsF(text_->font()).height() * kPadding;
  const QRectF text_rect = text_->boundingRect();
  const QSizeF box_size(text_rect.width() + 2.0 * pad, text_rect.height() + 2.0 * pad);
  box_->setRect(QRectF(QPointF(0.0, 0.0), box_size));
  text_->setPos(pad, pad);
  // Right of the line, or left of it where the box would leave the plot area.
  qreal box_x = line_x + pad;
  if (box_x + box_size.width() > plot.right()) box_x = line_x - pad - box_size.width();
  box_->setPos(std::max(box_x, plot.left()), plot.top() + pad);
  line_->setVisible(true);
  box_->setVisible(true);
}

void ChartHover::hide() {
  line_->setVisible(false);
  box_->setVisible(false);
}

}  // namespace lapsurgie::ui::detail
