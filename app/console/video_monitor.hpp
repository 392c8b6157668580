#pragma once
// The headless console's video: the source runs and every frame is measured
// as it is decoded (there is no screen), so the report shows the stream's
// rate, drops and latency up to the console's hands. Plain C++ (no Qt).

#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/video/stereo_source.hpp"
#include "lapsurgie/video/video_stats.hpp"
#include "video_setup.hpp"

namespace lapsurgie::app {

class VideoMonitor {
 public:
  /// Builds and starts the plan's source; `print_events` writes its events
  /// to stderr; `on_decoded` (the source's thread, must not block) hears
  /// each frame: the session's video heartbeat. It must outlive the monitor.
  /// `on_frame` (the source's thread, must not block) sees each frame (the recorder's feed).
  static Expected<std::unique_ptr<VideoMonitor>> start(
      const VideoPlan& plan, bool print_events, std::function<void()> on_decoded = {},
      std::function<void(const devices::video::StereoFrame&)> on_frame = {});
  ~VideoMonitor();
  VideoMonitor(const VideoMonitor&) = delete;
  VideoMonitor& operator=(const VideoMonitor&) = delete;

  void stop();
  /// The source's H.264 recording (StereoSource::start_recording).
  Expected<void> start_recording(const std::string& file);
  void stop_recording();
  [[nodiscard]] std::string recording_file() const { return source_->recording_file(); }
  [[nodiscard]] nlohmann::json report() const;

 private:
  VideoMonitor(const VideoPlan& plan, std::unique_ptr<devices::video::StereoSource> source, bool print_events,
               std::function<void()> on_decoded);
  void on_frame(const devices::video::StereoFrame& frame);
  void on_event(const devices::video::SourceEvent& event);

  VideoPlan plan_;
  std::unique_ptr<devices::video::StereoSource> source_;
  bool print_events_;
  std::function<void()> on_decoded_;
  std::function<void(const devices::video::StereoFrame&)> on_frame_;
  std::int64_t start_steady_ns_;
  mutable std::mutex mutex_;
  video::VideoStats stats_;
  std::vector<devices::video::SourceEvent> events_;
};

}  // namespace lapsurgie::app
