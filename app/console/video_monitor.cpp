#include "video_monitor.hpp"

#include <chrono>
#include <cstdio>

#include "video_report.hpp"

namespace lapsurgie::app {
namespace {

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

constexpr std::size_t kEventsKept = 1000;

}  // namespace

Expected<std::unique_ptr<VideoMonitor>> VideoMonitor::start(const VideoPlan& plan, bool print_events,
                                                            std::function<void()> on_decoded,
                                                            std::function<void(const devices::video::StereoFrame&)> on_frame) {
  auto source = devices::video::make_stereo_source(plan.source);
  if (!source) return source.error();
  std::unique_ptr<VideoMonitor> monitor(
      new VideoMonitor(plan, std::move(source).value(), print_events, std::move(on_decoded)));
  monitor->on_frame_ = std::move(on_frame);
  VideoMonitor* self = monitor.get();
  auto started = monitor->source_->start({[self](const devices::video::StereoFrame& frame) { self->on_frame(frame); },
                                          [self](const devices::video::SourceEvent& event) { self->on_event(event); }});
  if (!started) return started.error();
  return monitor;
}

VideoMonitor::VideoMonitor(const VideoPlan& plan, std::unique_ptr<devices::video::StereoSource> source,
                           bool print_events, std::function<void()> on_decoded)
    : plan_(plan),
      source_(std::move(source)),
      print_events_(print_events),
      on_decoded_(std::move(on_decoded)),
      start_steady_ns_(steady_ns()),
      stats_(std::max(3.0 / plan.source.fps, 0.1)) {}

VideoMonitor::~VideoMonitor() { stop(); }

void VideoMonitor::stop() {
  if (source_) source_->stop();
}

void VideoMonitor::on_frame(const devices::video::StereoFrame& frame) {
  {
    const std::lock_guard lock(mutex_);
    stats_.on_received(frame.stamp, frame.delivered_steady_ns);
    stats_.on_presented(frame.stamp, frame.first_packet_steady_ns, steady_ns(), realtime_ns());
  }
  if (on_frame_) on_frame_(frame);
  if (on_decoded_) on_decoded_();
}

Expected<void> VideoMonitor::start_recording(const std::string& file) { return source_->start_recording(file); }

void VideoMonitor::stop_recording() { source_->stop_recording(); }

void VideoMonitor::on_event(const devices::video::SourceEvent& event) {
  if (print_events_) {
    std::fprintf(stderr, "lapsurgie-console: video %s: %s\n", devices::video::to_string(event.kind),
                 event.message.c_str());
  }
  const std::lock_guard lock(mutex_);
  if (events_.size() < kEventsKept) events_.push_back(event);
}

nlohmann::json VideoMonitor::report() const {
  const std::lock_guard lock(mutex_);
  VideoReportInputs inputs;
  inputs.source = plan_.describe();
  inputs.pipeline = source_->description();
  inputs.presented_at = "decoded";
  inputs.summary = stats_.summary(steady_ns());
  inputs.counters = source_->counters();
  inputs.events = events_;
  inputs.start_steady_ns = start_steady_ns_;
  return video_report_json(inputs);
}

}  // namespace lapsurgie::app
