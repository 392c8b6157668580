#pragma once
// The text an arm's chart draws itself. QtCharts' own title and legend would
// each take a full row of the chart's height, so the arm's name (left) and a
// one-row legend of θ1, θ2 and insertion (right) share the top margin, above
// the plot area. QtCharts has no labels for level lines: each limit and
// warning line gets a small text item with its value, at the line's left end,
// next to the θ axis it is read on (the right end is "now", whose data must
// not be hidden, and sits next to the insertion axis in mm).
//
// Every item is a child of the QChart (chart coordinates, in grab() and the
// PNG export like the lines) and named by QGraphicsItem::data(kItemName):
// "<arm>.title", "<arm>.legend", "<arm>.limit.upper.label", …

#include <QColor>
#include <QFont>
#include <QPen>
#include <QString>
#include <vector>

class QChart;
class QGraphicsLineItem;
class QGraphicsRectItem;
class QGraphicsSimpleTextItem;
class QLineSeries;

namespace lapsurgie::ui::detail {

inline constexpr int kItemName = 0;  ///< QGraphicsItem::data key of the names above

class ChartLabels {
 public:
  struct LegendEntry {
    QString name;
    QPen pen;
  };
  enum class Side { above, below };

  ChartLabels(QChart& chart, const QString& key, const QString& title,
              const std::vector<LegendEntry>& legend);

  /// The widget's font (DPI-scaled); the title in bold.
  void set_font(const QFont& font);
  /// Height the top row needs: the chart's top margin.
  [[nodiscard]] qreal top_row_height() const;
  /// Height of one level label, for the θ range's headroom.
  [[nodiscard]] qreal level_label_height() const;

  /// A label for `line`, named "<key>.<name>.label"; returns its index.
  int add_level(QLineSeries& line, const QString& name, const QColor& colour);
  /// Its text and on which side of its line (at `value`, degrees) it is drawn.
  void set_level(int index, const QString& text, double value, Side side);

  /// Lays out the top row and puts the level labels beside their lines:
  /// after each change of the plot area or of the θ range.
  void place();

 private:
  struct Level {
    QLineSeries* line;
    QGraphicsSimpleTextItem* item;
    double value = 0.0;
    Side side = Side::above;
  };

  QChart& chart_;
  QString key_;
  QGraphicsSimpleTextItem* title_;
  QGraphicsRectItem* legend_;  ///< no pen or brush: its rect is the entries' bounds
  std::vector<QGraphicsLineItem*> legend_samples_;
  std::vector<QGraphicsSimpleTextItem*> legend_texts_;
  std::vector<Level> levels_;
  QFont font_;
};

}  // namespace lapsurgie::ui::detail
