#include "plot_labels.hpp"

#include <QBrush>
#include <QChart>
#include <QFontMetricsF>
#include <QGraphicsLineItem>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QLineSeries>
#include <algorithm>

namespace lapsurgie::ui::detail {
namespace {

constexpr qreal kLabelZ = 50.0;  ///< above the series and the grid

// Spacing in units of the font's height, so it scales with the font (DPI).
constexpr qreal kRowPadding = 0.2;     ///< above and below the top row's text
constexpr qreal kSideMargin = 0.35;    ///< chart edge → title, legend
constexpr qreal kSampleLength = 1.4;   ///< legend line sample
constexpr qreal kSampleGap = 0.3;      ///< sample → its name
constexpr qreal kEntryGap = 0.8;       ///< between legend entries
constexpr qreal kLevelInset = 0.3;     ///< plot area's left edge → level label

QGraphicsSimpleTextItem* text_item(QGraphicsItem* parent, const QString& name) {
  auto* item = new QGraphicsSimpleTextItem(parent);
  item->setData(kItemName, name);
  item->setZValue(kLabelZ);
  return item;
}

}  // namespace

ChartLabels::ChartLabels(QChart& chart, const QString& key, const QString& title,
                         const std::vector<LegendEntry>& legend)
    : chart_(chart),
      key_(key),
      title_(text_item(&chart, key + QStringLiteral(".title"))),
      legend_(new QGraphicsRectItem(&chart)) {
  title_->setText(title);
  legend_->setData(kItemName, key + QStringLiteral(".legend"));
  legend_->setZValue(kLabelZ);
  legend_->setPen(Qt::NoPen);
  legend_->setBrush(Qt::NoBrush);
  for (const LegendEntry& entry : legend) {
    auto* sample = new QGraphicsLineItem(legend_);
    QPen pen = entry.pen;
    pen.setWidthF(std::max<qreal>(pen.widthF(), 2.0));  // a 1 px sample is hard to tell apart
    sample->setPen(pen);
    legend_samples_.push_back(sample);
    auto* text = text_item(legend_, key + QStringLiteral(".legend.") + entry.name);
    text->setText(entry.name);
    legend_texts_.push_back(text);
  }
}

void ChartLabels::set_font(const QFont& font) {
  font_ = font;
  QFont bold = font;
  bold.setBold(true);
  title_->setFont(bold);
  for (QGraphicsSimpleTextItem* text : legend_texts_) text->setFont(font);
  for (Level& level : levels_) level.item->setFont(font);
}

qreal ChartLabels::top_row_height() const {
  QFont bold = font_;
  bold.setBold(true);
  return QFontMetricsF(bold).height() * (1.0 + 2.0 * kRowPadding);
}

qreal ChartLabels::level_label_height() const { return QFontMetricsF(font_).height(); }

int ChartLabels::add_level(QLineSeries& line, const QString& name, const QColor& colour) {
  QGraphicsSimpleTextItem* item = text_item(&chart_, key_ + QLatin1Char('.') + name + QStringLiteral(".label"));
  item->setBrush(colour);
  item->setFont(font_);
  levels_.push_back(Level{&line, item});
  return static_cast<int>(levels_.size()) - 1;
}

void ChartLabels::set_level(int index, const QString& text, double value, Side side) {
  Level& level = levels_.at(static_cast<std::size_t>(index));
  if (level.item->text() != text) level.item->setText(text);  // set per redraw: only repaint on change
  level.value = value;
  level.side = side;
}

void ChartLabels::place() {
  const qreal em = QFontMetricsF(font_).height();
  const qreal row_height = top_row_height();
  const qreal width = chart_.size().width();

  // Top row: the title at the left, the legend right-aligned, both centred in the row.
  const qreal title_y = (row_height - title_->boundingRect().height()) / 2.0;
  title_->setPos(kSideMargin * em, title_y);

  qreal x = 0.0;
  for (std::size_t i = 0; i < legend_texts_.size(); ++i) {
    QGraphicsLineItem* sample = legend_samples_[i];
    QGraphicsSimpleTextItem* text = legend_texts_[i];
    const qreal text_height = text->boundingRect().height();
    sample->setLine(x, text_height / 2.0, x + kSampleLength * em, text_height / 2.0);
    x += (kSampleLength + kSampleGap) * em;
    text->setPos(x, 0.0);
    x += text->boundingRect().width() + (i + 1 < legend_texts_.size() ? kEntryGap * em : 0.0);
  }
  const QRectF entries = legend_->childrenBoundingRect();
  legend_->setRect(entries);
  const qreal text_height = legend_texts_.empty() ? 0.0 : legend_texts_.front()->boundingRect().height();
  legend_->setPos(width - kSideMargin * em - entries.right(), (row_height - text_height) / 2.0);

  // Level labels: just beside their line, inside the plot area, at its left end.
  const QRectF plot = chart_.plotArea();
  for (const Level& level : levels_) {
    const qreal y = chart_.mapToPosition(QPointF(0.0, level.value), level.line).y();
    const qreal height = level.item->boundingRect().height();
    level.item->setPos(plot.left() + kLevelInset * em, level.side == Side::above ? y - height : y);
    // Only where it fits (a chart squeezed below its minimum has no room).
    level.item->setVisible(plot.contains(level.item->mapRectToParent(level.item->boundingRect())));
  }
}

}  // namespace lapsurgie::ui::detail
