#include <QFontMetrics>
#include <QPainter>
#include <algorithm>
#include <cmath>

#include "../display_format.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/ui/video/hud.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"
#include "lapsurgie/video/timestamp_strip.hpp"

namespace lapsurgie::ui::video {

namespace {

// Sizes as shares of the eye's height: the HMD shows each eye across its
// whole field of view, where ~2.6 % reads like body text on a monitor and
// the 10 % warning title cannot be missed.
constexpr double kTextShare = 0.026;
constexpr double kTitleShare = 0.10;
constexpr int kMinPixelSize = 9;       // only for small eyes (the preview), never at HMD sizes
constexpr double kMarginShare = 0.05;  // an HMD's view blurs towards its edges
constexpr double kWarningTopShare = 0.45;  // the warning box starts here (centred about 0.55): faults stay above it
constexpr double kWarningWidthShare = 0.60;
constexpr int kMaxFaults = 3;
constexpr int kMaxFaultLines = 2;
const QColor kRed(200, 0, 0);

HudArm hud_arm(const teleop::ArmTelemetry& arm, double theta_max_rad, double warning_rad) {
  HudArm out;
  out.state = arm.state;
  const ThetaLevel level1 = theta_level(arm.theta1, theta_max_rad, warning_rad);
  const ThetaLevel level2 = theta_level(arm.theta2, theta_max_rad, warning_rad);
  const bool second_worse =
      level2 > level1 || (level2 == level1 && !(std::abs(arm.theta1) >= std::abs(arm.theta2)));
  out.theta_index = second_worse ? 2 : 1;
  out.theta_level = second_worse ? level2 : level1;
  out.theta_deg = math::rad_to_deg(second_worse ? arm.theta2 : arm.theta1);
  return out;
}

QColor theta_background(ThetaLevel level) {
  return level == ThetaLevel::limit ? kRed : QColor(255, 190, 0);
}

QString side_letter(std::size_t arm) { return arm == 0 ? QObject::tr("L") : QObject::tr("R"); }

}  // namespace

HudVideo hud_video(const VideoFeed& feed) {
  HudVideo video;
  video.summary = feed.summary();
  const bool troubled = feed.state() == FeedState::stalled || feed.state() == FeedState::lost;
  if (troubled && feed.lastEvent()) video.source_problem = QString::fromStdString(feed.lastEvent()->message);
  if (const auto& frame = feed.latest(); frame && frame->eye_height() > 0) {
    // The strip is read from the left eye's image (its width sets the rows).
    video.stamp_strip_share =
        static_cast<double>(lapsurgie::video::timestamp_strip_height(frame->eye_width())) / frame->eye_height();
  }
  return video;
}

HudState hud_state_from(const teleop::TelemetryRecord& record, const std::array<double, 2>& theta_max_rad,
                        double warning_rad, const QStringList& faults) {
  HudState state;
  for (std::size_t i = 0; i < 2; ++i) state.arms[i] = hud_arm(record.arms[i], theta_max_rad[i], warning_rad);
  state.faults = faults;
  return state;
}

std::optional<VideoWarning> video_warning(const HudVideo& video, const QLocale& locale) {
  const auto& summary = video.summary;
  const QString problem = video.source_problem;
  if (summary.last_presented_age < 0.0) {
    return VideoWarning{QObject::tr("NO VIDEO"),
                        problem.isEmpty() ? QObject::tr("waiting for the first frame") : problem};
  }
  if (!summary.frozen) return std::nullopt;
  QString detail = QObject::tr("last new frame %1 s ago").arg(ui::detail::fixed(locale, summary.last_presented_age, 1));
  if (!problem.isEmpty()) detail += QStringLiteral(" — ") + problem;
  return VideoWarning{QObject::tr("FROZEN"), detail};
}

QString hud_stream_text(const lapsurgie::video::VideoSummary& summary, const QLocale& locale) {
  const QString fps = QObject::tr("%1 fps").arg(ui::detail::fixed(locale, summary.fps, 0));
  const auto& latency = summary.recent_glass_to_glass;
  const QString latency_text =
      latency.count == 0 ? QObject::tr("latency —")
                         : QObject::tr("latency p50 %1 / p99 %2 ms")
                               .arg(ui::detail::fixed(locale, latency.p50 * 1e3, 0), ui::detail::fixed(locale, latency.p99 * 1e3, 0));
  return fps + QStringLiteral(" · ") + latency_text;
}

namespace {

/// One eye's sizes, output pixels: vertical from its height, horizontal
/// also squeezed in half SBS.
struct Sizes {
  QFont text, title, detail;
  int line = 0;  ///< the text font's line height
  int pad_x = 0, pad_y = 0;
  int margin_x = 0, margin_y = 0;
};

QFont hud_font(const QFont& base, int pixel_size, bool bold, double squeeze_x) {
  QFont font(base);
  font.setPixelSize(std::max(kMinPixelSize, pixel_size));
  font.setBold(bold);
  // Half SBS: the display stretches each eye back to twice its width.
  font.setStretch(static_cast<int>(std::lround(100.0 * squeeze_x)));
  return font;
}

Sizes sizes(const QRect& eye, int dx, double squeeze_x, const QFont& base) {
  const int height = eye.height();
  Sizes s;
  const int text_px = static_cast<int>(std::lround(kTextShare * height));
  s.text = hud_font(base, text_px, true, squeeze_x);
  s.detail = hud_font(base, text_px, false, squeeze_x);
  s.title = hud_font(base, static_cast<int>(std::lround(kTitleShare * height)), true, squeeze_x);
  s.line = QFontMetrics(s.text).height();
  s.pad_y = std::max(2, s.text.pixelSize() / 4);
  s.pad_x = std::max(2, static_cast<int>(std::lround(s.text.pixelSize() / 2.0 * squeeze_x)));
  // Never so close to the edge that the disparity shift clips a band.
  s.margin_x = std::max(static_cast<int>(std::lround(kMarginShare * eye.width())), std::abs(dx) + s.pad_x);
  s.margin_y = static_cast<int>(std::lround(kMarginShare * height));
  return s;
}

/// A one-line band at (x, y): the text padded by pad_x, pad_y.
HudItem band(HudItem::Role role, int index, const QString& text, const QFont& font, const QColor& background,
             const QColor& foreground, int pad_x, int pad_y, int x, int y) {
  const QFontMetrics metrics(font);
  HudItem item{role, index, {}, {}, text, font, background, foreground};
  item.text_rect = QRect(x + pad_x, y + pad_y, metrics.horizontalAdvance(text), metrics.height());
  item.rect = item.text_rect.adjusted(-pad_x, -pad_y, pad_x, pad_y);
  return item;
}

void move_by(HudItem& item, int dx, int dy) {
  item.rect.translate(dx, dy);
  item.text_rect.translate(dx, dy);
}

/// Greedy word wrap onto at most max_lines lines of `width`; the last line
/// (or a single word too long for a line) elided with "…".
QStringList wrap(const QString& text, const QFontMetrics& metrics, int width, int max_lines) {
  const QStringList words = text.split(QLatin1Char(' '), Qt::SkipEmptyParts);
  QStringList lines;
  qsizetype next = 0;
  while (next < words.size() && lines.size() < max_lines) {
    if (lines.size() == max_lines - 1) {
      lines << metrics.elidedText(words.mid(next).join(QLatin1Char(' ')), Qt::ElideRight, width);
      break;
    }
    QString line = words[next++];
    while (next < words.size() && metrics.horizontalAdvance(line + QLatin1Char(' ') + words[next]) <= width) {
      line += QLatin1Char(' ') + words[next++];
    }
    lines << metrics.elidedText(line, Qt::ElideRight, width);
  }
  return lines;
}

/// Lines on one band of the widest line's width, from (x, y); returns its bottom (exclusive).
int add_block(QList<HudItem>& items, HudItem::Role role, int index, const QStringList& lines, const Sizes& s,
              int x, int y) {
  const QFontMetrics metrics(s.text);
  int width = 0;
  for (const QString& line : lines) width = std::max(width, metrics.horizontalAdvance(line));
  for (qsizetype i = 0; i < lines.size(); ++i) {
    const bool first = i == 0;
    const bool last = i + 1 == lines.size();
    const int text_y = y + s.pad_y + static_cast<int>(i) * s.line;
    HudItem item{role, index, {}, {}, lines[i], s.text, kRed, Qt::white};
    item.text_rect = QRect(x + s.pad_x, text_y, metrics.horizontalAdvance(lines[i]), s.line);
    // The lines' bands abut: one block, no two items overlapping.
    item.rect = QRect(x, first ? y : text_y, width + 2 * s.pad_x, s.line + (first ? s.pad_y : 0) + (last ? s.pad_y : 0));
    items << item;
  }
  return y + static_cast<int>(lines.size()) * s.line + 2 * s.pad_y;
}

void add_information(HudLayout& layout, const QRect& eye, int dx, const Sizes& s, const HudState& state,
                     const HudVideo& video) {
  const int left = eye.x() + dx + s.margin_x;
  const int right = eye.x() + dx + eye.width() - s.margin_x;  // exclusive
  const int strip = static_cast<int>(std::ceil(video.stamp_strip_share * eye.height()));
  const int top = eye.y() + std::max(s.margin_y, strip + s.pad_y);
  const int gap = s.pad_y;
  // The arms at the top corners, each θ warning under its arm's word.
  std::array<QRect, 2> columns;
  for (std::size_t i = 0; i < 2; ++i) {
    const HudArm& arm = state.arms[i];
    HudItem word = band(HudItem::Role::arm_state, static_cast<int>(i),
                        side_letter(i) + QStringLiteral("  ") + arm_state_text(arm.state), s.text,
                        arm_state_background(arm.state), arm_state_foreground(arm.state), s.pad_x, s.pad_y, left, top);
    if (i == 1) move_by(word, right - word.rect.right() - 1, 0);
    columns[i] = word.rect;
    layout.items << word;
    if (arm.theta_level == ThetaLevel::normal) continue;
    const QString text = QObject::tr("θ%1 %2° %3")
                             .arg(arm.theta_index)
                             .arg(ui::detail::fixed(QLocale(), arm.theta_deg, 1), theta_level_text(arm.theta_level));
    HudItem theta = band(HudItem::Role::theta, static_cast<int>(i), text, s.text, theta_background(arm.theta_level),
                         arm.theta_level == ThetaLevel::limit ? Qt::white : Qt::black, s.pad_x, s.pad_y, left,
                         word.rect.bottom() + 1 + gap);
    if (i == 1) move_by(theta, right - theta.rect.right() - 1, 0);
    columns[i] |= theta.rect;
    layout.items << theta;
  }
  int below = std::max(columns[0].bottom(), columns[1].bottom()) + 1;
  if (state.unsecured_link) {
    // Top centre between the arms; under them when it does not fit there.
    HudItem item = band(HudItem::Role::unsecured_link, 0, QObject::tr("UNSECURED LINK"), s.text, kRed, Qt::white,
                        s.pad_x, s.pad_y, 0, top);
    move_by(item, (left + right) / 2 - item.rect.center().x(), 0);
    const QRect spaced = item.rect.adjusted(-s.pad_x, 0, s.pad_x, 0);
    if (spaced.intersects(columns[0]) || spaced.intersects(columns[1])) {
      move_by(item, 0, below + gap - item.rect.top());
      below = item.rect.bottom() + 1;
    }
    layout.items << item;
  }
  // Faults under the top rows, above the warning box's place.
  const int limit = eye.y() + static_cast<int>(std::lround(kWarningTopShare * eye.height())) - gap;
  const int more_height = s.line + 2 * s.pad_y;
  const QFontMetrics metrics(s.text);
  const int total = static_cast<int>(state.faults.size());
  const int wanted = total <= kMaxFaults ? total : kMaxFaults - 1;
  int y = below + 2 * gap;
  int shown = 0;
  for (; shown < wanted; ++shown) {
    const QStringList lines = wrap(QObject::tr("FAULT: %1").arg(state.faults[shown]), metrics,
                                   right - left - 2 * s.pad_x, kMaxFaultLines);
    const int height = static_cast<int>(lines.size()) * s.line + 2 * s.pad_y;
    const bool more_follow = shown + 1 < total;
    if (y + height + (more_follow ? gap + more_height : 0) > limit) break;
    y = add_block(layout.items, HudItem::Role::fault, shown, lines, s, left, y) + gap;
  }
  if (shown < total && y + more_height <= limit) {
    const int more = total - shown;
    const QString text = more == 1 ? QObject::tr("+1 more fault") : QObject::tr("+%1 more faults").arg(more);
    layout.items << band(HudItem::Role::more_faults, shown, text, s.text, kRed, Qt::white, s.pad_x, s.pad_y, left, y);
  }
  // The stream at the bottom left.
  HudItem stream = band(HudItem::Role::stream, 0, hud_stream_text(video.summary), s.text, QColor(0, 0, 0, 170),
                        Qt::white, s.pad_x, s.pad_y, left, 0);
  move_by(stream, 0, eye.y() + eye.height() - s.margin_y - stream.rect.bottom() - 1);
  layout.items << stream;
}

void add_warning(HudLayout& layout, const QRect& eye, int dx, const Sizes& s, const VideoWarning& warning) {
  const int border = std::max(2, eye.height() / 100);
  const int width = static_cast<int>(std::lround(kWarningWidthShare * eye.width()));
  const int x = eye.x() + dx + (eye.width() - width) / 2;
  const int top = eye.y() + static_cast<int>(std::lround(kWarningTopShare * eye.height()));
  const int inner = width - 2 * border - 2 * s.pad_x;
  const int centre = x + width / 2;
  HudItem title = band(HudItem::Role::warning_title, 0, warning.title, s.title, QColor(), Qt::white, 0, 0, 0,
                       top + border + s.pad_y);
  move_by(title, centre - title.rect.center().x(), 0);
  layout.items << title;
  int y = title.rect.bottom() + 1;
  const QStringList lines = wrap(warning.detail, QFontMetrics(s.detail), inner, kMaxFaultLines);
  for (qsizetype i = 0; i < lines.size(); ++i) {
    HudItem line = band(HudItem::Role::warning_detail, static_cast<int>(i), lines[i], s.detail, QColor(), Qt::white,
                        0, 0, 0, y);
    move_by(line, centre - line.rect.center().x(), 0);
    layout.items << line;
    y = line.rect.bottom() + 1;
  }
  layout.warning_box = QRect(x, top, width, y + s.pad_y + border - top);
  layout.warning_border = border;
}

void draw_item(QPainter& painter, const HudItem& item) {
  if (item.background.isValid()) painter.fillRect(item.rect, item.background);
  painter.setFont(item.font);
  painter.setPen(item.foreground);
  painter.drawText(item.text_rect, Qt::AlignLeft | Qt::AlignVCenter | Qt::TextSingleLine, item.text);
}

bool on_warning(const HudItem& item) {
  return item.role == HudItem::Role::warning_title || item.role == HudItem::Role::warning_detail;
}

}  // namespace

HudLayout hud_layout(const QRect& eye, int dx, double squeeze_x, const HudState& state, const HudVideo& video,
                     const QFont& font, bool show_information) {
  HudLayout layout;
  layout.clip = eye;
  if (eye.isEmpty()) return layout;
  const Sizes s = sizes(eye, dx, squeeze_x, font);
  if (show_information) add_information(layout, eye, dx, s, state, video);
  if (const auto warning = video_warning(video)) add_warning(layout, eye, dx, s, *warning);
  return layout;
}

std::array<HudLayout, 2> hud_layouts(const lapsurgie::video::SbsLayout& layout, lapsurgie::video::SbsMode mode,
                                     int disparity_px, const HudState& state, const HudVideo& video,
                                     const QFont& font, bool show_information) {
  const double squeeze = mode == lapsurgie::video::SbsMode::half ? 0.5 : 1.0;
  const lapsurgie::video::HudDisparity disparity = lapsurgie::video::hud_disparity(mode, disparity_px);
  auto to_qrect = [](const lapsurgie::video::PixelRect& rect) { return QRect(rect.x, rect.y, rect.width, rect.height); };
  return {hud_layout(to_qrect(layout.left), disparity.left_dx, squeeze, state, video, font, show_information),
          hud_layout(to_qrect(layout.right), disparity.right_dx, squeeze, state, video, font, show_information)};
}

void paint_hud_layout(QPainter& painter, const HudLayout& layout) {
  if (layout.clip.isEmpty()) return;
  painter.save();
  painter.setClipRect(layout.clip);
  for (const HudItem& item : layout.items) {
    if (!on_warning(item)) draw_item(painter, item);
  }
  // The warning last: nothing hides it.
  if (!layout.warning_box.isEmpty()) {
    const int border = layout.warning_border;
    painter.fillRect(layout.warning_box, Qt::white);
    painter.fillRect(layout.warning_box.adjusted(border, border, -border, -border), kRed);
    for (const HudItem& item : layout.items) {
      if (on_warning(item)) draw_item(painter, item);
    }
  }
  painter.restore();
}

void paint_hud(QPainter& painter, const QRect& eye, int dx, double squeeze_x, const HudState& state,
               const HudVideo& video, bool show_information) {
  paint_hud_layout(painter, hud_layout(eye, dx, squeeze_x, state, video, painter.font(), show_information));
}

void paint_hud_in_both_eyes(QPainter& painter, const lapsurgie::video::SbsLayout& layout,
                            lapsurgie::video::SbsMode mode, int disparity_px, const HudState& state,
                            const HudVideo& video, bool show_information) {
  for (const HudLayout& eye : hud_layouts(layout, mode, disparity_px, state, video, painter.font(), show_information)) {
    paint_hud_layout(painter, eye);
  }
}

}  // namespace lapsurgie::ui::video
