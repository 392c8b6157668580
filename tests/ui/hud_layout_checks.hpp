#pragma once
// What a surgeon would see wrong in the HMD's HUD, read from its layout (as
// ui::audit_layout does for the main window's widgets): a text outside its
// eye (after the disparity shift), two texts overlapping, a text wider or
// taller than its band, information under the FROZEN / NO VIDEO box or over
// the picture's timestamp strip, a state word or θ value shortened with "…".
// And the crowded HUD the HMD tests check with it.
#include <QFontMetrics>
#include <QLocale>
#include <QStringList>
#include <QtTest>

#include "lapsurgie/ui/video/hud.hpp"

namespace lapsurgie::gui_test {

using HudRole = ui::video::HudItem::Role;

inline bool on_warning(const ui::video::HudItem& item) {
  return item.role == HudRole::warning_title || item.role == HudRole::warning_detail;
}

inline QString rect_text(const QRect& rect) {
  return QStringLiteral("(%1, %2 %3×%4)").arg(rect.x()).arg(rect.y()).arg(rect.width()).arg(rect.height());
}

/// One line per problem, empty when the HUD is drawn whole. strip_rows: the
/// top rows of the eye the timestamp strip occupies (output pixels).
inline QStringList hud_findings(const ui::video::HudLayout& layout, int strip_rows = 0) {
  QStringList findings;
  const QRect inner = layout.warning_box.adjusted(layout.warning_border, layout.warning_border,
                                                  -layout.warning_border, -layout.warning_border);
  for (qsizetype i = 0; i < layout.items.size(); ++i) {
    const auto& item = layout.items[i];
    const QString name = QStringLiteral("\"%1\" %2").arg(item.text, rect_text(item.rect));
    if (!layout.clip.contains(item.rect)) findings << name + QStringLiteral(": outside its eye ") + rect_text(layout.clip);
    if (!item.rect.contains(item.text_rect)) findings << name + QStringLiteral(": text outside its band");
    const QFontMetrics metrics(item.font);
    if (metrics.horizontalAdvance(item.text) > item.text_rect.width() || metrics.height() > item.text_rect.height()) {
      findings << name + QStringLiteral(": text %1×%2 does not fit %3")
                             .arg(metrics.horizontalAdvance(item.text))
                             .arg(metrics.height())
                             .arg(rect_text(item.text_rect));
    }
    if ((item.role == HudRole::arm_state || item.role == HudRole::theta) && item.text.contains(QChar(0x2026))) {
      findings << name + QStringLiteral(": elided");
    }
    if (on_warning(item)) {
      if (!inner.contains(item.rect)) findings << name + QStringLiteral(": off the warning box");
    } else {
      if (layout.warning_box.intersects(item.rect)) findings << name + QStringLiteral(": under the warning box");
      if (item.rect.top() < layout.clip.top() + strip_rows) findings << name + QStringLiteral(": over the timestamp strip");
    }
    for (qsizetype j = i + 1; j < layout.items.size(); ++j) {
      if (item.rect.intersects(layout.items[j].rect)) {
        findings << name + QStringLiteral(": overlaps \"%1\" %2").arg(layout.items[j].text, rect_text(layout.items[j].rect));
      }
    }
  }
  if (!layout.warning_box.isEmpty() && !layout.clip.contains(layout.warning_box)) {
    findings << QStringLiteral("warning box %1: outside its eye").arg(rect_text(layout.warning_box));
  }
  return findings;
}

inline QList<ui::video::HudItem> items_of(const ui::video::HudLayout& layout, HudRole role, int index = -1) {
  QList<ui::video::HudItem> out;
  for (const auto& item : layout.items) {
    if (item.role == role && (index < 0 || item.index == index)) out << item;
  }
  return out;
}

/// The lines of one role (and index) joined with spaces: the text as read.
inline QString joined(const ui::video::HudLayout& layout, HudRole role, int index = -1) {
  QStringList lines;
  for (const auto& item : items_of(layout, role, index)) lines << item.text;
  return lines.join(QLatin1Char(' '));
}

inline const QStringList& long_faults() {
  static const QStringList faults{
      QStringLiteral("left robot link lost: no measured state for 51.3 ms (deadline 50.0 ms); disengaged, fault "
                     "(acknowledge after the link is back)"),
      QStringLiteral("right robot link lost: no measured state for 63.8 ms (deadline 50.0 ms); disengaged, fault "
                     "(acknowledge after the link is back)"),
      QStringLiteral("left master sample 32.4 ms old (limit 20.0 ms): holding the instrument still until the "
                     "master's samples are fresh"),
  };
  return faults;
}

/// Both arms in long state words with θ warnings, three long faults, the
/// unsecured link.
inline ui::video::HudState crowded_hud_state() {
  ui::video::HudState state;
  state.arms[0] = {teleop::ArmState::clutched, ui::ThetaLevel::limit, 2, -45.0};
  state.arms[1] = {teleop::ArmState::disabled, ui::ThetaLevel::warning, 1, 41.2};
  state.faults = long_faults();
  state.unsecured_link = true;
  return state;
}

inline QString theta_text(const ui::video::HudArm& arm) {
  return QStringLiteral("θ%1 %2° %3")
      .arg(arm.theta_index)
      .arg(QLocale().toString(arm.theta_deg, 'f', 1), ui::theta_level_text(arm.theta_level));
}

inline const QString& long_source_problem() {
  static const QString problem = QStringLiteral(
      "source lost: udpsrc0: Could not get/set settings from/on resource: the camera's network link went down");
  return problem;
}

/// The crowded HUD's video: frozen 1.2 s with a long source problem, latency measured.
inline ui::video::HudVideo crowded_video() {
  ui::video::HudVideo video;
  video.summary.fps = 59.9;
  video.summary.recent_glass_to_glass = {120, 0.0452, 0.0618, 0.07};
  video.summary.last_presented_age = 1.2;
  video.summary.frozen = true;
  video.source_problem = long_source_problem();
  video.stamp_strip_share = 32.0 / 720.0;  // a 1280 × 720 eye's strip
  return video;
}

/// The crowded texts, each whole (state words, θ, all three faults, the stream
/// line, the FROZEN title and its detail), at sizes scaled to the eye.
inline void check_crowded_texts(const ui::video::HudLayout& layout, const ui::video::HudState& state,
                                const ui::video::HudVideo& video, double squeeze) {
  QCOMPARE(joined(layout, HudRole::arm_state, 0), QStringLiteral("L  CLUTCHED"));
  QCOMPARE(joined(layout, HudRole::arm_state, 1), QStringLiteral("R  DISABLED"));
  QCOMPARE(joined(layout, HudRole::theta, 0), theta_text(state.arms[0]));
  QCOMPARE(joined(layout, HudRole::theta, 1), theta_text(state.arms[1]));
  QCOMPARE(joined(layout, HudRole::unsecured_link), QStringLiteral("UNSECURED LINK"));
  // At HMD sizes a ~120-character fault fits its two lines: read whole.
  for (int i = 0; i < state.faults.size(); ++i) {
    QCOMPARE(joined(layout, HudRole::fault, i), QStringLiteral("FAULT: ") + state.faults[i]);
  }
  QVERIFY(items_of(layout, HudRole::more_faults).isEmpty());
  QCOMPARE(joined(layout, HudRole::stream), ui::video::hud_stream_text(video.summary));
  const auto warning = ui::video::video_warning(video);
  QVERIFY(warning);
  QCOMPARE(joined(layout, HudRole::warning_title), warning->title);
  QCOMPARE(joined(layout, HudRole::warning_detail), warning->detail);
  const int height = layout.clip.height();
  for (const auto& item : layout.items) {
    QCOMPARE(item.font.stretch(), squeeze < 1.0 ? 50 : 100);
    const double share = static_cast<double>(item.font.pixelSize()) / height;
    if (item.role == HudRole::warning_title) {
      QVERIFY2(share >= 0.08, qPrintable(QString::number(share)));
    } else {
      QVERIFY2(share >= 0.02 && share <= 0.03, qPrintable(item.text + QLatin1Char(' ') + QString::number(share)));
    }
  }
}

}  // namespace lapsurgie::gui_test
