#pragma once
// The thread adapter between a stereo source (frames and events on
// GStreamer's threads) and the GUI thread. Only the newest frame is handed
// over, through one queued call that coalesces: a frame replaced before the
// GUI took it is received but never presented, and VideoStats counts it as
// dropped. The feed owns the VideoStats (GUI thread): the views report each
// frame they put on screen through presented(), and summary() / the
// summaryChanged signal (≈ 4 Hz) say what the surgeon actually saw.

#include <QObject>
#include <QString>
#include <QTimer>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/video/stereo_frame.hpp"
#include "lapsurgie/devices/video/stereo_source.hpp"
#include "lapsurgie/video/video_stats.hpp"

namespace lapsurgie::ui::video {

/// The two clocks the statistics need; injected by tests to drive time.
struct FeedClocks {
  std::function<std::int64_t()> steady_ns;    ///< CLOCK_MONOTONIC, ns
  std::function<std::int64_t()> realtime_ns;  ///< CLOCK_REALTIME, ns since the epoch
  static FeedClocks system();
};

/// What the source last said about itself.
enum class FeedState {
  no_source,  ///< nothing started (frames may still be delivered by hand)
  starting,   ///< pipeline playing, no frame yet
  streaming,
  stalled,
  lost,
};
/// "no source", "starting", "streaming", "stalled", "lost".
QString feed_state_text(FeedState state);

class VideoFeed : public QObject {
  Q_OBJECT

 public:
  static constexpr double kSummaryRateHz = 4.0;
  static constexpr double kDefaultFreezeAfter = 0.1;  ///< s: six frames at 60 fps

  explicit VideoFeed(QObject* parent = nullptr, double freeze_after = kDefaultFreezeAfter,
                     FeedClocks clocks = FeedClocks::system());
  ~VideoFeed() override;  ///< stops the source: no callback runs afterwards
  VideoFeed(const VideoFeed&) = delete;
  VideoFeed& operator=(const VideoFeed&) = delete;

  /// Takes the source and starts it with this feed's callbacks. `label` names
  /// it for people ("simulator, UDP 5600"); empty: the pipeline description.
  /// The error is the source's (a missing element, a bad description).
  Expected<bool> start(std::unique_ptr<devices::video::StereoSource> source, const QString& label = {});
  /// Stops and releases the source. Idempotent.
  void stop();

  /// A frame, from any thread (the source's callback; tests call it directly).
  /// Arrival time: frame.delivered_steady_ns, or the feed's clock when 0.
  void deliver(const devices::video::StereoFrame& frame);
  /// A source event, from any thread.
  void deliverEvent(const devices::video::SourceEvent& event);
  /// Hears every frame delivered, on the source's thread (the recorder's
  /// feed: it must not block). Empty: none.
  void setFrameObserver(std::function<void(const devices::video::StereoFrame&)> observer);
  /// The running source's H.264 recording (StereoSource::start_recording);
  /// refused without a source. GUI thread.
  Expected<void> startRecording(const std::string& file);
  void stopRecording();
  /// The file the source records into now ("" when none); any thread.
  [[nodiscard]] std::string recordingFile() const;

  /// GUI thread: a view put `frame` on screen just now. A frame already
  /// reported (the same frame in a second view, or drawn again) counts once.
  void presented(const devices::video::StereoFrame& frame);

  /// The newest frame the GUI took (nullopt before the first).
  [[nodiscard]] const std::optional<devices::video::StereoFrame>& latest() const { return latest_; }
  /// As of the last refresh (≈ 4 Hz, and when the first frame is presented).
  [[nodiscard]] const lapsurgie::video::VideoSummary& summary() const { return summary_; }
  [[nodiscard]] FeedState state() const { return state_; }
  [[nodiscard]] const std::optional<devices::video::SourceEvent>& lastEvent() const { return last_event_; }
  [[nodiscard]] QString sourceLabel() const { return label_; }
  void setSourceLabel(const QString& label);
  [[nodiscard]] double freezeAfter() const { return stats_.freeze_after(); }
  /// The running source's own counters and pipeline (nullopt / "" without one), for the report.
  [[nodiscard]] std::optional<devices::video::SourceCounters> sourceCounters() const;
  [[nodiscard]] std::string sourceDescription() const;

 public slots:
  /// Recomputes the summary now and emits summaryChanged (the timer calls it).
  void refreshSummary();

 signals:
  /// GUI thread: the newest frame, for the views to show.
  void frameArrived(const lapsurgie::devices::video::StereoFrame& frame);
  /// GUI thread: every source event, in order.
  void sourceEvent(const lapsurgie::devices::video::SourceEvent& event);
  void stateChanged(lapsurgie::ui::video::FeedState state);
  void summaryChanged(const lapsurgie::video::VideoSummary& summary);
  void sourceLabelChanged(const QString& label);
  /// GUI thread: a frame never presented before reached the screen (once
  /// per frame, whichever view drew it): the loop's video heartbeat.
  void newFramePresented();

 private:
  struct Arrival {
    std::optional<lapsurgie::video::FrameStamp> stamp;
    std::int64_t steady_ns = 0;
  };
  void take_pending();  // GUI thread
  void handle_event(const devices::video::SourceEvent& event);

  FeedClocks clocks_;
  lapsurgie::video::VideoStats stats_;
  lapsurgie::video::VideoSummary summary_;
  QTimer summary_timer_;
  std::unique_ptr<devices::video::StereoSource> source_;
  QString label_;
  FeedState state_ = FeedState::no_source;
  std::optional<devices::video::SourceEvent> last_event_;
  std::optional<devices::video::StereoFrame> latest_;
  const void* presented_storage_ = nullptr;  ///< identity of the last frame reported presented
  std::uint64_t presented_sequence_ = 0;
  bool presented_any_ = false;

  // Handed over from the source's threads (guarded by mutex_). Every arrival
  // is kept, so that received counts and frame-number gaps stay exact even
  // when the GUI thread is slow; only the newest frame's pixels are kept.
  std::mutex mutex_;
  std::optional<devices::video::StereoFrame> pending_frame_;
  std::vector<Arrival> pending_arrivals_;
  std::function<void(const devices::video::StereoFrame&)> frame_observer_;
  bool take_posted_ = false;
};

}  // namespace lapsurgie::ui::video
