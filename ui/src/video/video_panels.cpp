#include "lapsurgie/ui/video/video_panels.hpp"

#include <QWidget>
#include <cmath>

#include "lapsurgie/ui/console_panels.hpp"
#include "lapsurgie/ui/session_pump.hpp"
#include "lapsurgie/ui/video/hmd_window.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"
#include "lapsurgie/ui/video/video_preview.hpp"

namespace lapsurgie::ui::video {

VideoPanels::VideoPanels(ViewBackend backend, const Preferences& preferences, QWidget* window)
    : QObject(window),
      backend_(backend),
      preferences_(preferences),
      feed_(new VideoFeed(this)),
      preview_(new VideoPreview(*feed_, backend, window)) {
  preview_->setObjectName(QStringLiteral("videoPreview"));
  connect(preview_, &VideoPreview::hmdWindowRequested, this, &VideoPanels::set_hmd_open);
}

VideoPanels::~VideoPanels() {
  delete hmd_.data();  // a top-level window: nobody else deletes it
}

Expected<bool> VideoPanels::start(std::unique_ptr<devices::video::StereoSource> source, const QString& label) {
  return feed_->start(std::move(source), label);
}

void VideoPanels::follow_session(ConsolePanels& panels, const std::array<double, 2>& theta_max_rad) {
  theta_max_rad_ = theta_max_rad;
  connect(&panels.pump(), &SessionPump::eventArrived, this,
          [this](const teleop::Event& event) { faults_.on_event(event); });
  connect(&panels.pump(), &SessionPump::telemetryArrived, this, &VideoPanels::show_telemetry);
  // What the surgeon sees is what the loop supervises (video_lost): each
  // new frame on screen, never a decoded one the GUI thread did not draw.
  // (The panels are the context: no call once they are gone.)
  connect(feed_, &VideoFeed::newFramePresented, &panels, [&panels] { panels.control().frame_presented(); });
}

void VideoPanels::show_telemetry(const TelemetryBatch& batch) {
  if (!batch.latest) return;
  const teleop::TelemetryRecord& record = *batch.latest;
  faults_.on_states({record.arms[0].state, record.arms[1].state}, record.any_fault_latched);
  const QStringList faults = faults_.any() ? faults_.text().split(QLatin1Char('\n')) : QStringList{};
  const double warning_rad = preferences_.warning_band_deg * M_PI / 180.0;
  hud_ = hud_state_from(record, theta_max_rad_, warning_rad, faults);
  hud_.unsecured_link = unsecured_link_;
  if (hmd_) hmd_->setHudState(hud_);
}

void VideoPanels::set_unsecured_link(bool unsecured) {
  unsecured_link_ = unsecured;
  hud_.unsecured_link = unsecured;
  if (hmd_) hmd_->setHudState(hud_);
}

void VideoPanels::apply_preferences(const Preferences& preferences) {
  const bool moved = preferences.hmd_screen != preferences_.hmd_screen;
  preferences_ = preferences;
  if (!hmd_) return;
  hmd_->setSbsMode(preferences.hmd_sbs_mode);
  hmd_->setHudDisparity(preferences.hud_disparity_px);
  if (moved) {
    const QString note = hmd_->showOn(preferences.hmd_screen);
    if (!note.isEmpty()) emit notice(note);
  }
}

void VideoPanels::set_hmd_open(bool open) {
  if (!open) {
    if (hmd_) hmd_->close();
    preview_->setHmdWindowOpen(false);
    preview_->view()->setFrameDivisor(1);
    return;
  }
  if (!hmd_) {
    hmd_ = new HmdWindow(*feed_, backend_);
    // The console ends with its main window, even while the HMD shows.
    hmd_->setAttribute(Qt::WA_QuitOnClose, false);
    hmd_->setSbsMode(preferences_.hmd_sbs_mode);
    hmd_->setHudDisparity(preferences_.hud_disparity_px);
    hmd_->setHudState(hud_);
    // The surgeon's window draws a new frame before the preview does: the
    // views draw in the order they were told of the frame.
    disconnect(feed_, &VideoFeed::frameArrived, preview_->view(), &StereoView::showFrame);
    connect(feed_, &VideoFeed::frameArrived, preview_->view(), &StereoView::showFrame);
    connect(hmd_, &HmdWindow::closed, preview_, [this] {
      preview_->setHmdWindowOpen(false);
      preview_->view()->setFrameDivisor(1);
    });
  }
  const QString note = hmd_->showOn(preferences_.hmd_screen);
  preview_->setHmdWindowOpen(true);
  // The surgeon's view gets every frame; the assistant's preview every other one (≤ 30 Hz).
  preview_->view()->setFrameDivisor(2);
  if (!note.isEmpty()) emit notice(note);
}

}  // namespace lapsurgie::ui::video
