#include "lapsurgie/ui/video/video_feed.hpp"

#include <chrono>
#include <utility>

namespace lapsurgie::ui::video {

namespace dv = devices::video;

FeedClocks FeedClocks::system() {
  // steady_clock is CLOCK_MONOTONIC and system_clock CLOCK_REALTIME on Linux:
  // the clocks the sources and the sender stamp with.
  return FeedClocks{
      [] {
        return std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::steady_clock::now().time_since_epoch())
            .count();
      },
      [] {
        return std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::system_clock::now().time_since_epoch())
            .count();
      }};
}

QString feed_state_text(FeedState state) {
  switch (state) {
    case FeedState::no_source: return QObject::tr("no source");
    case FeedState::starting: return QObject::tr("starting");
    case FeedState::streaming: return QObject::tr("streaming");
    case FeedState::stalled: return QObject::tr("stalled");
    case FeedState::lost: return QObject::tr("lost");
  }
  return QObject::tr("lost");
}

VideoFeed::VideoFeed(QObject* parent, double freeze_after, FeedClocks clocks)
    : QObject(parent), clocks_(std::move(clocks)), stats_(freeze_after) {
  summary_timer_.setInterval(static_cast<int>(1000.0 / kSummaryRateHz));
  connect(&summary_timer_, &QTimer::timeout, this, &VideoFeed::refreshSummary);
  summary_timer_.start();
  summary_ = stats_.summary(clocks_.steady_ns());
}

VideoFeed::~VideoFeed() { stop(); }

std::optional<dv::SourceCounters> VideoFeed::sourceCounters() const {
  if (!source_) return std::nullopt;
  return source_->counters();
}

std::string VideoFeed::sourceDescription() const { return source_ ? source_->description() : std::string(); }

Expected<bool> VideoFeed::start(std::unique_ptr<dv::StereoSource> source, const QString& label) {
  stop();
  if (!source) return Error{"no video source given"};
  dv::SourceCallbacks callbacks;
  callbacks.on_frame = [this](const dv::StereoFrame& frame) { deliver(frame); };
  callbacks.on_event = [this](const dv::SourceEvent& event) { deliverEvent(event); };
  auto started = source->start(std::move(callbacks));
  if (!started) return started;
  source_ = std::move(source);
  setSourceLabel(label.isEmpty() ? QString::fromStdString(source_->description()) : label);
  if (state_ == FeedState::no_source) {
    state_ = FeedState::starting;
    emit stateChanged(state_);
  }
  return true;
}

void VideoFeed::stop() {
  if (!source_) return;
  source_->stop();  // joins: no callback after this
  source_.reset();
  state_ = FeedState::no_source;
  emit stateChanged(state_);
}

void VideoFeed::setSourceLabel(const QString& label) {
  if (label == label_) return;
  label_ = label;
  emit sourceLabelChanged(label_);
}

void VideoFeed::deliver(const dv::StereoFrame& frame) {
  const std::int64_t arrival_ns = frame.delivered_steady_ns != 0 ? frame.delivered_steady_ns : clocks_.steady_ns();
  bool post = false;
  {
    const std::lock_guard lock(mutex_);
    pending_frame_ = frame;  // the previous one, if the GUI did not take it, is never presented
    // Bounded for a GUI thread that stops taking them (100 s at 60 fps): the
    // arrivals left out show up as gaps in the frame numbers, i.e. dropped.
    constexpr std::size_t kMaxPendingArrivals = 6000;
    if (pending_arrivals_.size() < kMaxPendingArrivals) pending_arrivals_.push_back(Arrival{frame.stamp, arrival_ns});
    post = !std::exchange(take_posted_, true);
    if (frame_observer_) frame_observer_(frame);
  }
  if (post) QMetaObject::invokeMethod(this, &VideoFeed::take_pending, Qt::QueuedConnection);
}

void VideoFeed::setFrameObserver(std::function<void(const dv::StereoFrame&)> observer) {
  const std::lock_guard lock(mutex_);
  frame_observer_ = std::move(observer);
}

Expected<void> VideoFeed::startRecording(const std::string& file) {
  if (!source_) return Error{"no video source is running"};
  return source_->start_recording(file);
}

void VideoFeed::stopRecording() {
  if (source_) source_->stop_recording();
}

std::string VideoFeed::recordingFile() const { return source_ ? source_->recording_file() : std::string(); }

void VideoFeed::deliverEvent(const dv::SourceEvent& event) {
  // Events are rare and each one matters: one queued call per event, in order.
  QMetaObject::invokeMethod(this, [this, event] { handle_event(event); }, Qt::QueuedConnection);
}

void VideoFeed::take_pending() {
  std::optional<dv::StereoFrame> frame;
  std::vector<Arrival> arrivals;
  {
    const std::lock_guard lock(mutex_);
    frame.swap(pending_frame_);
    arrivals.swap(pending_arrivals_);
    take_posted_ = false;
  }
  for (const Arrival& arrival : arrivals) stats_.on_received(arrival.stamp, arrival.steady_ns);
  if (!frame) return;
  latest_ = std::move(frame);
  emit frameArrived(*latest_);
}

void VideoFeed::handle_event(const dv::SourceEvent& event) {
  last_event_ = event;
  FeedState state = state_;
  switch (event.kind) {
    case dv::SourceEventKind::started: state = FeedState::starting; break;
    case dv::SourceEventKind::streaming: state = FeedState::streaming; break;
    case dv::SourceEventKind::stalled: state = FeedState::stalled; break;
    case dv::SourceEventKind::lost: state = FeedState::lost; break;
    case dv::SourceEventKind::format_changed: break;  // frames go on at the new format
  }
  emit sourceEvent(event);
  if (state != state_) {
    state_ = state;
    emit stateChanged(state_);
  }
}

void VideoFeed::presented(const dv::StereoFrame& frame) {
  if (presented_any_ && frame.storage.get() == presented_storage_ && frame.sequence == presented_sequence_) return;
  const bool first = !presented_any_;
  presented_any_ = true;
  presented_storage_ = frame.storage.get();
  presented_sequence_ = frame.sequence;
  stats_.on_presented(frame.stamp, frame.first_packet_steady_ns, clocks_.steady_ns(), clocks_.realtime_ns());
  emit newFramePresented();
  // The first picture ends "NO VIDEO", and a new one "FROZEN", at once, not
  // at the next tick (the warnings appear at the tick, ≤ 1 / kSummaryRateHz late).
  if (first || summary_.frozen) refreshSummary();
}

void VideoFeed::refreshSummary() {
  summary_ = stats_.summary(clocks_.steady_ns());
  emit summaryChanged(summary_);
}

}  // namespace lapsurgie::ui::video
