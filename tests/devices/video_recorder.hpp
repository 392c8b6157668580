#pragma once
// What a stereo source delivered to a test: its events, how many frames, the
// first `keep` frames themselves (their storage keeps the pixels; keep 0 for
// long streams, so the decoder's buffers are not held) and the stamp and
// timing of every stamped frame. Tests wait on it.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <vector>

#include "lapsurgie/devices/video/stereo_source.hpp"

namespace lapsurgie::devices::video {

/// A base for the capture times tests write into the stamp strip: a minute
/// ahead of this machine's clock, fixed for the run, so the values stay
/// exact to compare and a frame is never older than the stall timeout (a
/// source drops such frames as stale).
inline std::int64_t test_capture_base_ns() {
  static const std::int64_t base_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count() +
      60'000'000'000LL;
  return base_ns;
}

struct ReceivedStamp {
  lapsurgie::video::FrameStamp stamp;
  int eye_width = 0;
  int eye_height = 0;
  std::int64_t first_packet_steady_ns = 0;
  std::int64_t delivered_steady_ns = 0;
};

struct SourceRecorder {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<SourceEvent> events;
  std::vector<StereoFrame> frames;     ///< the first `keep` frames
  std::size_t keep = 16;
  std::uint64_t frame_count = 0;
  std::vector<ReceivedStamp> stamped;  ///< every frame with a readable stamp

  SourceCallbacks callbacks() {
    SourceCallbacks callbacks;
    callbacks.on_frame = [this](const StereoFrame& frame) {
      const std::lock_guard lock(mutex);
      ++frame_count;
      if (frames.size() < keep) frames.push_back(frame);
      if (frame.stamp) {
        stamped.push_back({*frame.stamp, frame.eye_width(), frame.eye_height(), frame.first_packet_steady_ns,
                           frame.delivered_steady_ns});
      }
      changed.notify_all();
    };
    callbacks.on_event = [this](const SourceEvent& event) {
      const std::lock_guard lock(mutex);
      events.push_back(event);
      changed.notify_all();
    };
    return callbacks;
  }
  // Predicates on counters change without an event: look again every 20 ms.
  bool wait(const std::function<bool()>& done, std::chrono::milliseconds timeout = std::chrono::seconds(15)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock lock(mutex);
    while (!done()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      changed.wait_for(lock, std::chrono::milliseconds(20));
    }
    return true;
  }
  [[nodiscard]] std::size_t count(SourceEventKind kind) const {
    return static_cast<std::size_t>(
        std::count_if(events.begin(), events.end(), [kind](const SourceEvent& e) { return e.kind == kind; }));
  }
  [[nodiscard]] std::optional<std::uint32_t> last_index() const {
    if (stamped.empty()) return std::nullopt;
    return stamped.back().stamp.frame_index;
  }
};

}  // namespace lapsurgie::devices::video
