#pragma once
// One look for the θ/insertion charts, live (plot_arm_chart.cpp) and in
// review (review/review_chart.cpp): colours, pens, axes and series keys.

#include <QChart>
#include <QColor>
#include <QPen>
#include <QString>
#include <QValueAxis>

#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::ui::plot_style {

// Colour-blind-safe enough: blue and orange for the angles, and the dash
// patterns tell limit from warning even without colour.
inline const QColor kTheta1Colour{0x1f, 0x77, 0xb4};
inline const QColor kTheta2Colour{0xff, 0x7f, 0x0e};
inline const QColor kInsertionColour{0x7f, 0x7f, 0x7f};
inline const QColor kLimitColour{0xd6, 0x27, 0x28};
inline const QColor kWarningColour{0xe6, 0x9f, 0x00};
// Level labels in darker shades of their lines' colours: amber text on white is hard to read.
inline const QColor kLimitTextColour{0xb0, 0x1e, 0x1f};
inline const QColor kWarningTextColour{0x8a, 0x5f, 0x00};

/// A cosmetic pen: its width is in pixels whatever the chart's scale.
inline QPen line_pen(const QColor& colour, qreal width, Qt::PenStyle style = Qt::SolidLine) {
  QPen pen(colour, width, style);
  pen.setCosmetic(true);
  return pen;
}

/// A value axis owned by and added to `chart`.
inline QValueAxis* add_axis(QChart& chart, Qt::Alignment alignment, const QString& title) {
  auto* axis = new QValueAxis(&chart);
  axis->setTitleText(title);
  chart.addAxis(axis, alignment);
  return axis;
}

/// "left" / "right": the series' object-name prefix.
inline QString arm_key(teleop::Arm arm) { return QString::fromLatin1(teleop::to_string(arm).data()); }

}  // namespace lapsurgie::ui::plot_style
