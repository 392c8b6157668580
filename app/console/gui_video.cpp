#include "gui_video.hpp"

#include <QStatusBar>
#include <chrono>
#include <iostream>

#include "lapsurgie/ui/console_panels.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"
#include "lapsurgie/ui/video/video_panels.hpp"
#include "lapsurgie/ui/video/video_preview.hpp"
#include "video_report.hpp"

namespace lapsurgie::app {
namespace {

constexpr std::size_t kEventsKept = 1000;

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

GuiVideo::GuiVideo(const VideoPlan& plan, const ui::Preferences& preferences, ui::MainWindow& window)
    : plan_(plan), start_steady_ns_(steady_ns()) {
  if (!plan.enabled) return;
  const ui::video::ViewBackend backend = ui::video::preferred_view_backend();
  view_ = backend == ui::video::ViewBackend::opengl ? "opengl" : "raster";
  panels_ = new ui::video::VideoPanels(backend, preferences, &window);
  window.attach_video(panels_->preview());
  QObject::connect(panels_, &ui::video::VideoPanels::notice, &window,
                   [&window](const QString& text) { window.statusBar()->showMessage(text); });
  events_connection_ = QObject::connect(&panels_->feed(), &ui::video::VideoFeed::sourceEvent, &window,
                   [this](const devices::video::SourceEvent& event) {
                     if (events_.size() < kEventsKept) events_.push_back(event);
                   });
  devices::video::SourceOptions options;
  options.output = ui::video::source_format_for(backend);
  auto source = devices::video::make_stereo_source(plan.source, options);
  auto started = source ? panels_->start(std::move(source).value(), QString::fromStdString(plan.describe()))
                        : Expected<bool>(source.error());
  if (!started) {
    const QString text = QObject::tr("No video: %1 (%2)")
                             .arg(QString::fromStdString(started.error().message),
                                  QString::fromStdString(plan.describe()));
    std::cerr << "lapsurgie-console: " << text.toStdString() << "\n";
    window.statusBar()->showMessage(text);
  }
}

GuiVideo::~GuiVideo() { QObject::disconnect(events_connection_); }

void GuiVideo::set_unsecured_link(bool unsecured) {
  if (panels_) panels_->set_unsecured_link(unsecured);
}

void GuiVideo::follow_session(ui::ConsolePanels& panels, const teleop::TeleopConfig& config) {
  if (!panels_) return;
  panels_->follow_session(panels, {config.arms[0].profile.theta_max, config.arms[1].profile.theta_max});
}

void GuiVideo::apply_preferences(const ui::Preferences& preferences) {
  if (panels_) panels_->apply_preferences(preferences);
}

void GuiVideo::open_hmd() {
  if (panels_) panels_->set_hmd_open(true);
}

nlohmann::json GuiVideo::report() {
  if (!panels_) return nullptr;
  ui::video::VideoFeed& feed = panels_->feed();
  feed.refreshSummary();
  VideoReportInputs inputs;
  inputs.source = plan_.describe();
  inputs.pipeline = feed.sourceDescription();
  inputs.presented_at = "on screen";
  inputs.summary = feed.summary();
  inputs.counters = feed.sourceCounters().value_or(devices::video::SourceCounters{});
  inputs.events = events_;
  inputs.start_steady_ns = start_steady_ns_;
  nlohmann::json document = video_report_json(inputs);
  document["view"] = view_;
  return document;
}

ui::video::VideoFeed* GuiVideo::endoscope_feed() const { return plan_.enabled && panels_ ? &panels_->feed() : nullptr; }

}  // namespace lapsurgie::app
