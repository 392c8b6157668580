#pragma once
// What the surgeon's video path is doing, measured where the frames are shown:
// frames received / presented / dropped (gaps in the senders' frame numbers),
// the presented frame rate, glass-to-glass latency (capture stamp in the image
// → on screen, CLOCK_REALTIME), the latency the console itself adds (first RTP
// packet of a frame → on screen, CLOCK_MONOTONIC) and whether the image is
// frozen. Fixed memory, O(1) per frame; not thread-safe (one owner thread).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "lapsurgie/video/frame_latency_histogram.hpp"
#include "lapsurgie/video/timestamp_strip.hpp"

namespace lapsurgie::video {

struct LatencySummary {
  std::uint64_t count = 0;
  double p50 = 0.0;  ///< s
  double p99 = 0.0;  ///< s
  double max = 0.0;  ///< s
};

struct VideoSummary {
  std::uint64_t received = 0;    ///< frames the source delivered
  std::uint64_t presented = 0;   ///< frames put on screen
  std::uint64_t dropped = 0;     ///< frame numbers never received (gaps), plus frames received but never presented
  std::uint64_t unstamped = 0;   ///< presented frames without a readable stamp
  double fps = 0.0;              ///< presented frames per second over the last second
  LatencySummary glass_to_glass;  ///< whole run
  LatencySummary console_added;   ///< whole run; empty for sources without RTP
  LatencySummary recent_glass_to_glass;  ///< the last ~2 s, for the HUD
  double last_presented_age = -1.0;  ///< s since the last new frame was presented; −1 before the first
  bool frozen = false;  ///< no new frame for longer than the freeze threshold, or the same frame shown again
  // Breakdown and diagnostics (extensions of the contract):
  std::uint64_t dropped_gaps = 0;      ///< part of dropped: frame numbers never received
  std::uint64_t dropped_replaced = 0;  ///< part of dropped: received, replaced by a newer frame before presentation
  std::uint64_t repeated = 0;          ///< presentations of the frame_index already on screen (counted in presented)
  std::uint64_t stamps_from_future = 0;  ///< stamps later than their presentation: the sender's clock runs ahead (not in the latencies)
};

class VideoStats {
 public:
  /// freeze_after: a new frame must arrive within this (s), else frozen.
  explicit VideoStats(double freeze_after = 0.1);

  /// The source delivered a frame. A jump back in frame_index (the sender
  /// restarted) starts a new sequence and counts no gap.
  void on_received(const std::optional<FrameStamp>& stamp, std::int64_t steady_ns);
  /// A frame reached the screen: call once per frame shown, not on repaints.
  /// The frame last received counts as presented. A stamp with the
  /// frame_index already on screen is a repeat: frozen at once, no latency
  /// sample, not counted in fps. first_packet_steady_ns = 0 when unknown.
  void on_presented(const std::optional<FrameStamp>& stamp, std::int64_t first_packet_steady_ns,
                    std::int64_t presented_steady_ns, std::int64_t presented_realtime_ns);
  /// fps counts new presentations in (now − 1 s, now]; in the first second
  /// after the first one, (n − 1) / (now − first). recent_glass_to_glass
  /// covers presentations in (now − 2 s, now]. frozen is false before the
  /// first presentation (there is no image; the source's events say why).
  [[nodiscard]] VideoSummary summary(std::int64_t now_steady_ns) const;
  [[nodiscard]] double freeze_after() const { return freeze_after_; }

 private:
  static constexpr std::size_t kWindowCapacity = 1024;  // > 2 s at 240 fps
  struct Presentation {
    std::int64_t steady_ns = 0;
    double glass_to_glass = -1.0;  // s; < 0: no latency sample (unstamped, clock ahead)
  };

  double freeze_after_;
  FrameLatencyHistogram glass_to_glass_;
  FrameLatencyHistogram console_added_;
  std::array<Presentation, kWindowCapacity> window_{};  // new presentations, a ring
  std::size_t window_next_ = 0;
  std::size_t window_size_ = 0;
  std::uint64_t received_ = 0;
  std::uint64_t presented_ = 0;
  std::uint64_t repeated_ = 0;
  std::uint64_t unstamped_ = 0;
  std::uint64_t dropped_gaps_ = 0;
  std::uint64_t dropped_replaced_ = 0;
  std::uint64_t stamps_from_future_ = 0;
  bool frame_waiting_ = false;  // received and not yet presented
  bool repeat_on_screen_ = false;
  std::optional<std::uint32_t> last_received_index_;
  std::optional<FrameStamp> last_presented_stamp_;
  std::optional<std::int64_t> first_presented_ns_;
  std::int64_t last_new_presented_ns_ = 0;
};

}  // namespace lapsurgie::video
