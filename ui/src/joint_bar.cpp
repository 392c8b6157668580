#include "joint_bar.hpp"

#include <QFontMetrics>
#include <QPaintEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>

#include "display_format.hpp"

namespace lapsurgie::ui::detail {

namespace {

constexpr int kMarkerOverhang = 3;  ///< the commanded marker reaches this far above and below the track
constexpr int kTrackHeight = 14;
constexpr int kRangeGap = 2;        ///< between the track and its range numbers
constexpr int kRangePointSize = 9;
constexpr int kWordPadding = 4;     ///< px either side of the level word on its colour

QFont range_font(const QFont& base) {
  QFont font = base;
  font.setPointSize(kRangePointSize);
  return font;
}

QColor fill_colour(JointLevel level, bool stale) {
  if (stale) return QColor(0x9a, 0xa0, 0xa6);
  switch (level) {
    case JointLevel::normal: return QColor(0x4a, 0x6f, 0x9c);
    case JointLevel::warning: return QColor(0xf0, 0xb0, 0x00);
    case JointLevel::limit: return QColor(0xc0, 0x1c, 0x28);
  }
  return QColor(0xc0, 0x1c, 0x28);
}

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

bool same(const JointDisplay& a, const JointDisplay& b) {
  return a.name == b.name && a.valid == b.valid && same(a.lower_deg, b.lower_deg) &&
         same(a.upper_deg, b.upper_deg) && same(a.measured_deg, b.measured_deg) &&
         same(a.commanded_deg, b.commanded_deg) && a.value_text == b.value_text && a.level == b.level;
}

QString degrees(const QLocale& locale, double deg) { return fixed(locale, deg, 1) + QStringLiteral("°"); }

}  // namespace

JointBar::JointBar(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  joint_.value_text = kNoValue;
}

QSize JointBar::sizeHint() const {
  const int height = kMarkerOverhang + kTrackHeight + kRangeGap + QFontMetrics(range_font(font())).height() + 2;
  return {220, height};
}

QSize JointBar::minimumSizeHint() const { return {100, sizeHint().height()}; }

void JointBar::show_joint(const JointDisplay& joint, bool stale) {
  if (shown_once_ && stale == stale_ && same(joint, joint_)) return;
  joint_ = joint;
  stale_ = stale;
  shown_once_ = true;
  setAccessibleName(joint.name);
  QString description;
  if (joint.valid) {
    description = tr("measured %1, commanded %2, range %3 to %4")
                      .arg(joint.value_text, degrees(locale(), joint.commanded_deg),
                           degrees(locale(), joint.lower_deg), degrees(locale(), joint.upper_deg));
    const QString level = joint_level_text(joint.level);
    if (!level.isEmpty()) description += QStringLiteral(", ") + level;
    if (stale) description += tr(", bridge silent (last known)");
  } else {
    description = tr("no data");
  }
  setAccessibleDescription(description);
  setToolTip(joint.name + QStringLiteral(": ") + description);
  update();
}

double JointBar::x_of(double deg, double left, double right) const {
  const double span = joint_.upper_deg - joint_.lower_deg;
  if (!(span > 0.0) || !std::isfinite(deg)) return left;
  const double fraction = std::clamp((deg - joint_.lower_deg) / span, 0.0, 1.0);
  return left + fraction * (right - left);
}

void JointBar::paintEvent(QPaintEvent* /*event*/) {
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  const double left = 1.0;
  const double right = width() - 1.0;
  const QRectF track(left, kMarkerOverhang, right - left, kTrackHeight);
  const bool drawable = joint_.valid && joint_.upper_deg > joint_.lower_deg;

  painter.setPen(Qt::NoPen);
  painter.setBrush(drawable && !stale_ ? QColor(0xe3, 0xe6, 0xea) : QColor(0xee, 0xee, 0xee));
  painter.drawRect(track);
  if (drawable) {
    // Where the levels change, so the operator sees a limit coming.
    const auto band = [&](double from_deg, double to_deg, const QColor& colour) {
      const double x0 = x_of(from_deg, left, right);
      const double x1 = x_of(to_deg, left, right);
      painter.fillRect(QRectF(std::min(x0, x1), track.top(), std::abs(x1 - x0), track.height()), colour);
    };
    const QColor warning_tint = stale_ ? QColor(0xdd, 0xdd, 0xdd) : QColor(0xf7, 0xe3, 0xa1);
    const QColor limit_tint = stale_ ? QColor(0xcc, 0xcc, 0xcc) : QColor(0xef, 0xb3, 0xb8);
    band(joint_.lower_deg, joint_.lower_deg + kJointWarningDeg, warning_tint);
    band(joint_.upper_deg - kJointWarningDeg, joint_.upper_deg, warning_tint);
    band(joint_.lower_deg, joint_.lower_deg + kJointLimitDeg, limit_tint);
    band(joint_.upper_deg - kJointLimitDeg, joint_.upper_deg, limit_tint);

    // The fill grows from zero (or the nearer end when zero is outside the range).
    const double zero_x = x_of(0.0, left, right);
    const double measured_x = x_of(joint_.measured_deg, left, right);
    const QRectF fill(std::min(zero_x, measured_x), track.top() + 3.0, std::abs(measured_x - zero_x),
                      track.height() - 6.0);
    painter.fillRect(fill, fill_colour(joint_.level, stale_));
    if (joint_.lower_deg < 0.0 && joint_.upper_deg > 0.0) {
      painter.fillRect(QRectF(zero_x - 0.5, track.top(), 1.0, track.height()), QColor(0x5f, 0x63, 0x68));
    }
  }
  painter.setPen(QPen(QColor(0x8a, 0x8f, 0x96), 1.0));
  painter.setBrush(Qt::NoBrush);
  painter.drawRect(track);
  if (!drawable) return;

  const QColor ink = stale_ ? QColor(0x70, 0x70, 0x70) : QColor(0x1b, 0x1b, 0x1b);
  // Commanded: thin, reaching past the track; measured: thick, inside it.
  const double commanded_x = x_of(joint_.commanded_deg, left, right);
  painter.setPen(QPen(ink, 1.5));
  painter.drawLine(QPointF(commanded_x, 0.0), QPointF(commanded_x, track.bottom() + kMarkerOverhang));
  const double measured_x = x_of(joint_.measured_deg, left, right);
  painter.setPen(QPen(Qt::white, 1.0));
  painter.setBrush(ink);
  painter.drawRect(QRectF(measured_x - 2.5, track.top() + 0.5, 5.0, track.height() - 1.0));

  painter.setFont(range_font(font()));
  painter.setPen(palette().color(QPalette::WindowText));
  const QRectF text_row(left, track.bottom() + kRangeGap, right - left, QFontMetrics(painter.font()).height() + 2);
  const QLocale here = locale();
  painter.drawText(text_row, Qt::AlignLeft | Qt::AlignTop, fixed(here, joint_.lower_deg, 0) + QStringLiteral("°"));
  painter.drawText(text_row, Qt::AlignRight | Qt::AlignTop, fixed(here, joint_.upper_deg, 0) + QStringLiteral("°"));

  // Colour always with its word: the level, centred between the range numbers.
  const QString word = levelText();
  if (word.isEmpty()) return;
  QFont bold = painter.font();
  bold.setBold(true);
  painter.setFont(bold);
  const QFontMetrics metrics(bold);
  const double word_width = metrics.horizontalAdvance(word) + 2.0 * kWordPadding;
  const QRectF pill(text_row.center().x() - word_width / 2.0, text_row.top(), word_width, metrics.height() + 2.0);
  if (!stale_) {
    painter.setPen(Qt::NoPen);
    painter.setBrush(fill_colour(joint_.level, false));
    painter.drawRoundedRect(pill, 2.0, 2.0);
  }
  painter.setPen(stale_ ? ink : (joint_.level == JointLevel::warning ? QColor(Qt::black) : QColor(Qt::white)));
  painter.drawText(pill, Qt::AlignCenter, word);
}

}  // namespace lapsurgie::ui::detail
