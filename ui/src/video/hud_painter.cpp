#include <QFontMetrics>
#include <QPainter>
#include <QPen>
#include <algorithm>
#include <cmath>

#include "../display_format.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/ui/video/hud.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"

namespace lapsurgie::ui::video {

namespace {

constexpr int kMaxFaultLines = 3;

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

QFont hud_font(int pixel_size, bool bold = true) {
  QFont font;
  font.setPixelSize(std::max(8, pixel_size));
  font.setBold(bold);
  return font;
}

/// A word on a band: text in `foreground` on `background`, padded.
QRect draw_label(QPainter& painter, const QPoint& anchor, bool right_aligned, const QString& text,
                 const QColor& background, const QColor& foreground, int padding) {
  const QFontMetrics metrics(painter.font());
  const QSize size(metrics.horizontalAdvance(text) + 2 * padding, metrics.height() + padding);
  QRect box(anchor, size);
  if (right_aligned) box.moveRight(anchor.x());
  painter.fillRect(box, background);
  painter.setPen(foreground);
  painter.drawText(box, Qt::AlignCenter, text);
  return box;
}

QColor theta_background(ThetaLevel level) {
  return level == ThetaLevel::limit ? QColor(200, 0, 0) : QColor(255, 190, 0);
}

QString side_letter(std::size_t arm) { return arm == 0 ? QObject::tr("L") : QObject::tr("R"); }

}  // namespace

HudVideo hud_video(const VideoFeed& feed) {
  HudVideo video;
  video.summary = feed.summary();
  const bool troubled = feed.state() == FeedState::stalled || feed.state() == FeedState::lost;
  if (troubled && feed.lastEvent()) video.source_problem = QString::fromStdString(feed.lastEvent()->message);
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

void paint_hud(QPainter& painter, const QRect& eye, int dx, double squeeze_x, const HudState& state,
               const HudVideo& video, bool show_information) {
  if (eye.isEmpty()) return;
  painter.save();
  painter.setClipRect(eye);
  painter.translate(eye.x() + dx, eye.y());
  painter.scale(squeeze_x, 1.0);
  // Drawn in the eye as the surgeon sees it: width × height before squeezing.
  const int width = static_cast<int>(std::lround(eye.width() / squeeze_x));
  const int height = eye.height();
  const int text_px = std::max(10, height * 32 / 1000);
  const int padding = std::max(2, text_px / 3);
  const int margin_x = width / 20;
  const int margin_y = height / 20;

  if (show_information) {
    painter.setFont(hud_font(text_px));
    int below_arms = margin_y;
    for (std::size_t i = 0; i < 2; ++i) {
      const HudArm& arm = state.arms[i];
      const bool right = i == 1;
      const QPoint anchor(right ? width - margin_x : margin_x, margin_y);
      const QRect band = draw_label(painter, anchor, right, side_letter(i) + QStringLiteral("  ") + arm_state_text(arm.state),
                                    arm_state_background(arm.state), arm_state_foreground(arm.state), padding);
      int bottom = band.bottom();
      if (arm.theta_level != ThetaLevel::normal) {
        const QString text = QObject::tr("θ%1 %2° %3")
                                 .arg(arm.theta_index)
                                 .arg(ui::detail::fixed(QLocale(), arm.theta_deg, 1), theta_level_text(arm.theta_level));
        const QColor foreground = arm.theta_level == ThetaLevel::limit ? Qt::white : Qt::black;
        const QRect warning = draw_label(painter, QPoint(anchor.x(), band.bottom() + padding), right, text,
                                         theta_background(arm.theta_level), foreground, padding);
        bottom = warning.bottom();
      }
      below_arms = std::max(below_arms, bottom);
    }
    const QFontMetrics metrics(painter.font());
    int y = below_arms + 2 * padding;
    const int lines = std::min<int>(static_cast<int>(state.faults.size()), kMaxFaultLines);
    for (int line = 0; line < lines; ++line) {
      QString text = QObject::tr("FAULT: %1").arg(state.faults[line]);
      if (line == kMaxFaultLines - 1 && state.faults.size() > kMaxFaultLines) {
        text = QObject::tr("FAULT: %1 more").arg(state.faults.size() - kMaxFaultLines + 1);
      }
      text = metrics.elidedText(text, Qt::ElideRight, width - 2 * margin_x - 2 * padding);
      const QRect box = draw_label(painter, QPoint(margin_x, y), false, text, QColor(200, 0, 0), Qt::white, padding);
      y = box.bottom() + padding;
    }
    if (state.unsecured_link) {
      // Top centre, between the arms' labels: never hidden by them or the faults.
      const QString text = QObject::tr("UNSECURED LINK");
      const QSize size(metrics.horizontalAdvance(text) + 2 * padding, metrics.height() + padding);
      draw_label(painter, QPoint((width - size.width()) / 2, margin_y), false, text, QColor(200, 0, 0), Qt::white,
                 padding);
    }
    const QString stream = hud_stream_text(video.summary);
    const QSize stream_size(metrics.horizontalAdvance(stream) + 2 * padding, metrics.height() + padding);
    draw_label(painter, QPoint(margin_x, height - margin_y - stream_size.height()), false, stream,
               QColor(0, 0, 0, 170), Qt::white, padding);
  }

  if (const auto warning = video_warning(video)) {
    const QRect box(width / 5, height * 2 / 5, width * 3 / 5, height / 4);
    painter.fillRect(box, QColor(200, 0, 0));
    painter.setPen(QPen(Qt::white, std::max(2, height / 100)));
    painter.drawRect(box);
    painter.setPen(Qt::white);
    painter.setFont(hud_font(height / 10));
    painter.drawText(box.adjusted(0, 0, 0, -box.height() / 3), Qt::AlignCenter, warning->title);
    painter.setFont(hud_font(text_px, false));
    painter.drawText(box.adjusted(padding, box.height() * 2 / 3 - padding, -padding, -padding),
                     Qt::AlignCenter | Qt::TextWordWrap, warning->detail);
  }
  painter.restore();
}

void paint_hud_in_both_eyes(QPainter& painter, const lapsurgie::video::SbsLayout& layout,
                            lapsurgie::video::SbsMode mode, int disparity_px, const HudState& state,
                            const HudVideo& video, bool show_information) {
  const double squeeze = mode == lapsurgie::video::SbsMode::half ? 0.5 : 1.0;
  const lapsurgie::video::HudDisparity disparity = lapsurgie::video::hud_disparity(mode, disparity_px);
  auto to_qrect = [](const lapsurgie::video::PixelRect& rect) { return QRect(rect.x, rect.y, rect.width, rect.height); };
  paint_hud(painter, to_qrect(layout.left), disparity.left_dx, squeeze, state, video, show_information);
  paint_hud(painter, to_qrect(layout.right), disparity.right_dx, squeeze, state, video, show_information);
}

}  // namespace lapsurgie::ui::video
