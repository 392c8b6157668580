#pragma once
// The main window's view of the endoscope: both eyes side by side (fitted),
// the HUD's FROZEN / NO VIDEO warning over them (arms and faults have their
// own panels there), a statistics line (source, fps,
// glass-to-glass and console-added latency, received / presented / dropped,
// the source's state with its last message) and a button that asks for the
// HMD window.

#include <QLocale>
#include <QString>
#include <QWidget>

#include "lapsurgie/ui/video/hud.hpp"
#include "lapsurgie/ui/video/stereo_view.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"

class QLabel;
class QPushButton;

namespace lapsurgie::ui::video {

/// "59.9 fps · glass-to-glass p50 45.2 / p99 61.0 ms · console-added p50 3.1 /
/// p99 5.0 ms · received 1200 · presented 1198 · dropped 2" (latencies over the whole run; "—" without).
QString video_stats_text(const lapsurgie::video::VideoSummary& summary, const QLocale& locale = QLocale());
/// "streaming", or "lost: <the source's message>".
QString feed_status_text(const VideoFeed& feed);

class VideoPreview : public QWidget {
  Q_OBJECT

 public:
  /// The feed must outlive the preview.
  VideoPreview(VideoFeed& feed, ViewBackend backend, QWidget* parent = nullptr);

  [[nodiscard]] StereoView* view() const { return view_; }
  [[nodiscard]] QPushButton* hmdButton() const { return hmd_button_; }
  /// The texts shown, for tests.
  [[nodiscard]] QString sourceText() const;
  [[nodiscard]] QString statsText() const;
  [[nodiscard]] QString statusText() const;

 public slots:
  /// Whether the HMD window is open (checks the button, no signal).
  void setHmdWindowOpen(bool open);
  /// Re-reads the feed (its signals call it).
  void refreshStats();

 signals:
  /// The user asks to open (true) or close (false) the HMD window.
  void hmdWindowRequested(bool open);

 private:
  VideoFeed& feed_;
  StereoView* view_;
  QLabel* source_;
  QLabel* stats_;
  QLabel* status_;
  QPushButton* hmd_button_;
};

}  // namespace lapsurgie::ui::video
