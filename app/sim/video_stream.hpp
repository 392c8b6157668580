#pragma once
// The simulator's endoscope stream (or the calibration camera's) in its own thread: at the camera's frame
// rate (absolute deadlines on steady_clock; ordinary scheduling, so the
// real-time measured loop always goes first), it takes the newest scene from
// the loop's mailbox, renders both eyes side by side, stamps the frame
// (capture time = CLOCK_REALTIME at render start, frame_index +1 per
// rendered frame) and pushes it to the H.264/RTP sender. A tick missed
// because a frame took too long is skipped, never caught up in a burst.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/video/h264_sender.hpp"
#include "lapsurgie/sim/endoscope_renderer.hpp"
#include "lapsurgie/sim/scene_snapshot.hpp"
#include "lapsurgie/sim/stereo_camera.hpp"
#include "lapsurgie/teleop/latency_histogram.hpp"

namespace lapsurgie::app {

struct VideoStreamSettings {
  std::string name = "video";   ///< which stream, in messages ("calibration camera")
  std::string host = "127.0.0.1";
  int port = 0;
  sim::StereoCamera camera;     ///< its fps is the stream's
  std::string camera_source;    ///< file or "default", for the report
  sim::RenderContent content;   ///< the endoscope's view (with the tip target) or the calibration camera's
  std::string srtp_key_file;    ///< non-empty: SRTP keyed by this file (--srtp-key)
};

/// Final after stop().
struct VideoStreamStatistics {
  std::uint64_t frames_rendered = 0;
  std::uint64_t frames_pushed = 0;             ///< accepted by the sender
  std::uint64_t frames_dropped_by_sender = 0;  ///< the encoder was still busy
  std::uint64_t push_failures = 0;             ///< refused for another reason (pipeline error)
  std::uint64_t ticks_skipped = 0;             ///< frame times missed (a frame took too long)
  std::uint64_t ticks_without_scene = 0;       ///< before the loop offered its first scene
  double duration = 0.0;                       ///< s, first to last tick
  teleop::LatencyHistogram render;             ///< render + stamp, s
  teleop::LatencyHistogram push;               ///< copy into the sender, s
  std::string error;                           ///< the sender's error, empty while it works

  /// Frames rendered per second over the run.
  [[nodiscard]] double sustained_fps() const {
    return duration > 0.0 ? static_cast<double>(frames_rendered) / duration : 0.0;
  }
};

class VideoStream {
 public:
  /// Creates the sender (its pipeline starts here) and the renderer; the
  /// error says why a stream cannot exist.
  static Expected<std::unique_ptr<VideoStream>> create(const VideoStreamSettings& settings,
                                                       const sim::SceneMailbox& scenes);
  ~VideoStream();
  VideoStream(const VideoStream&) = delete;
  VideoStream& operator=(const VideoStream&) = delete;

  void start();
  /// Stops and joins the thread, then ends the stream.
  void stop();
  /// The sender's error, once, when it has failed (the thread stops then); any thread.
  std::optional<std::string> take_failure();

  [[nodiscard]] const VideoStreamSettings& settings() const { return settings_; }
  [[nodiscard]] const VideoStreamStatistics& statistics() const { return statistics_; }

 private:
  VideoStream(const VideoStreamSettings& settings, const sim::SceneMailbox& scenes,
              std::unique_ptr<devices::video::H264Sender> sender);
  void run();
  /// Renders, stamps and pushes one frame; false when the sender has failed.
  bool frame(const sim::SceneSnapshot& scene);

  VideoStreamSettings settings_;
  const sim::SceneMailbox& scenes_;
  std::unique_ptr<devices::video::H264Sender> sender_;
  sim::EndoscopeRenderer renderer_;
  sim::I420Image image_;
  std::uint32_t frame_index_ = 0;
  VideoStreamStatistics statistics_;  // the thread's until stop()

  std::mutex failure_mutex_;
  std::optional<std::string> failure_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace lapsurgie::app
