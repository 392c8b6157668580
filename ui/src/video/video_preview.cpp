#include "lapsurgie/ui/video/video_preview.hpp"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include "../display_format.hpp"

namespace lapsurgie::ui::video {

namespace {

QString latency_text(const QLocale& locale, const lapsurgie::video::LatencySummary& latency) {
  if (latency.count == 0) return ui::detail::kNoValue;
  return QObject::tr("p50 %1 / p99 %2 ms")
      .arg(ui::detail::fixed(locale, latency.p50 * 1e3, 1), ui::detail::fixed(locale, latency.p99 * 1e3, 1));
}

}  // namespace

QString video_stats_text(const lapsurgie::video::VideoSummary& summary, const QLocale& locale) {
  return QObject::tr("%1 fps · glass-to-glass %2 · console-added %3 · received %4 · presented %5 · dropped %6")
      .arg(ui::detail::fixed(locale, summary.fps, 1), latency_text(locale, summary.glass_to_glass),
           latency_text(locale, summary.console_added), locale.toString(static_cast<qulonglong>(summary.received)),
           locale.toString(static_cast<qulonglong>(summary.presented)),
           locale.toString(static_cast<qulonglong>(summary.dropped)));
}

QString feed_status_text(const VideoFeed& feed) {
  QString text = feed_state_text(feed.state());
  if (feed.lastEvent() && !feed.lastEvent()->message.empty()) {
    text += QStringLiteral(": ") + QString::fromStdString(feed.lastEvent()->message);
  }
  return text;
}

VideoPreview::VideoPreview(VideoFeed& feed, ViewBackend backend, QWidget* parent)
    : QWidget(parent), feed_(feed) {
  view_ = new StereoView(backend, this);
  view_->setObjectName(QStringLiteral("videoView"));
  view_->setSbsMode(lapsurgie::video::SbsMode::full);  // each eye fitted into its half
  view_->setOverlay([this](QPainter& painter, const lapsurgie::video::SbsLayout& layout) {
    paint_hud_in_both_eyes(painter, layout, lapsurgie::video::SbsMode::full, 0, HudState{}, hud_video(feed_),
                           /*show_information=*/false);
  });
  source_ = new QLabel(this);
  source_->setTextFormat(Qt::PlainText);
  source_->setObjectName(QStringLiteral("videoSource"));
  stats_ = new QLabel(this);
  stats_->setTextFormat(Qt::PlainText);
  stats_->setObjectName(QStringLiteral("videoStats"));
  stats_->setWordWrap(true);  // the figures take two lines on a narrow screen, never cut off
  status_ = new QLabel(this);
  status_->setTextFormat(Qt::PlainText);
  status_->setObjectName(QStringLiteral("videoStatus"));
  status_->setWordWrap(true);
  hmd_button_ = new QPushButton(tr("HMD window"), this);
  hmd_button_->setCheckable(true);
  hmd_button_->setToolTip(tr("Open or close the head-mounted display's window"));

  auto* footer = new QHBoxLayout;
  auto* texts = new QVBoxLayout;
  texts->addWidget(source_);
  texts->addWidget(stats_);
  texts->addWidget(status_);
  footer->addLayout(texts, 1);
  footer->addWidget(hmd_button_, 0, Qt::AlignTop);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(view_, 1);
  layout->addLayout(footer);

  connect(hmd_button_, &QPushButton::toggled, this, &VideoPreview::hmdWindowRequested);
  connect(&feed_, &VideoFeed::frameArrived, view_, &StereoView::showFrame);
  connect(view_, &StereoView::presented, &feed_, &VideoFeed::presented);
  connect(&feed_, &VideoFeed::summaryChanged, this, &VideoPreview::refreshStats);
  connect(&feed_, &VideoFeed::stateChanged, this, &VideoPreview::refreshStats);
  connect(&feed_, &VideoFeed::sourceEvent, this, &VideoPreview::refreshStats);
  connect(&feed_, &VideoFeed::sourceLabelChanged, this, &VideoPreview::refreshStats);
  connect(view_, &StereoView::problemChanged, this, &VideoPreview::refreshStats);
  if (feed_.latest()) view_->showFrame(*feed_.latest());
  refreshStats();
}

QString VideoPreview::sourceText() const { return source_->text(); }
QString VideoPreview::statsText() const { return stats_->text(); }
QString VideoPreview::statusText() const { return status_->text(); }

void VideoPreview::setHmdWindowOpen(bool open) {
  const QSignalBlocker blocker(hmd_button_);
  hmd_button_->setChecked(open);
}

void VideoPreview::refreshStats() {
  const QString label = feed_.sourceLabel().isEmpty() ? tr("none") : feed_.sourceLabel();
  source_->setText(tr("Source: %1").arg(source_->fontMetrics().elidedText(label, Qt::ElideMiddle, 600)));
  source_->setToolTip(label);
  stats_->setText(video_stats_text(feed_.summary(), locale()));
  QString status = feed_status_text(feed_);
  if (!view_->problem().isEmpty()) status += QStringLiteral(" — ") + view_->problem();
  status_->setText(status);
  view_->refresh();
}

}  // namespace lapsurgie::ui::video
