#include "lapsurgie/video/video_stats.hpp"

#include <algorithm>
#include <cmath>

namespace lapsurgie::video {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;
constexpr std::int64_t kFpsWindowNs = kNsPerS;         // fps over the last second
constexpr std::int64_t kRecentWindowNs = 2 * kNsPerS;  // the HUD's latency

double seconds(std::int64_t ns) { return static_cast<double>(ns) / 1e9; }

LatencySummary summarise(const FrameLatencyHistogram& histogram) {
  return LatencySummary{histogram.count(), histogram.quantile(0.50), histogram.quantile(0.99),
                        histogram.max()};
}

// Nearest-rank quantile of sorted values (as the histogram ranks).
double nearest_rank(const double* sorted, std::size_t count, double q) {
  const auto rank = std::max<std::size_t>(
      static_cast<std::size_t>(std::ceil(q * static_cast<double>(count))), 1);
  return sorted[rank - 1];
}

}  // namespace

VideoStats::VideoStats(double freeze_after) : freeze_after_(freeze_after) {}

void VideoStats::on_received(const std::optional<FrameStamp>& stamp, std::int64_t /*steady_ns*/) {
  ++received_;
  if (frame_waiting_) ++dropped_replaced_;  // the one waiting will never be shown
  frame_waiting_ = true;
  if (!stamp) return;
  if (last_received_index_) {
    // Modulo 2^32, so the counter may wrap; a step back (or a jump of half the
    // range) is a restarted sender, a new sequence without a gap.
    const std::uint32_t step = stamp->frame_index - *last_received_index_;
    if (step >= 1 && step < 0x8000'0000U) dropped_gaps_ += step - 1;
  }
  last_received_index_ = stamp->frame_index;
}

void VideoStats::on_presented(const std::optional<FrameStamp>& stamp,
                              std::int64_t first_packet_steady_ns, std::int64_t presented_steady_ns,
                              std::int64_t presented_realtime_ns) {
  ++presented_;
  frame_waiting_ = false;
  // A repeat is the same stamp, capture time included: a restarted sender
  // numbers its frames from 0 again, and its frame 0 is a new image.
  if (stamp && last_presented_stamp_ == stamp) {
    ++repeated_;
    repeat_on_screen_ = true;
    return;
  }
  repeat_on_screen_ = false;
  last_new_presented_ns_ = presented_steady_ns;
  if (!first_presented_ns_) first_presented_ns_ = presented_steady_ns;

  Presentation presentation{presented_steady_ns, -1.0};
  if (stamp) {
    last_presented_stamp_ = stamp;
    const std::int64_t latency_ns = presented_realtime_ns - stamp->capture_ns;
    if (stamp->capture_ns == 0) {
      // numbered but not timed: no glass-to-glass sample
    } else if (latency_ns >= 0) {
      presentation.glass_to_glass = seconds(latency_ns);
      glass_to_glass_.add(presentation.glass_to_glass);
    } else {
      ++stamps_from_future_;
    }
  } else {
    ++unstamped_;
    last_presented_stamp_.reset();
  }
  if (first_packet_steady_ns > 0 && presented_steady_ns >= first_packet_steady_ns) {
    console_added_.add(seconds(presented_steady_ns - first_packet_steady_ns));
  }
  window_[window_next_] = presentation;
  window_next_ = (window_next_ + 1) % kWindowCapacity;
  window_size_ = std::min(window_size_ + 1, kWindowCapacity);
}

VideoSummary VideoStats::summary(std::int64_t now_steady_ns) const {
  VideoSummary out;
  out.received = received_;
  out.presented = presented_;
  out.dropped_gaps = dropped_gaps_;
  out.dropped_replaced = dropped_replaced_;
  out.dropped = dropped_gaps_ + dropped_replaced_;
  out.unstamped = unstamped_;
  out.repeated = repeated_;
  out.stamps_from_future = stamps_from_future_;
  out.glass_to_glass = summarise(glass_to_glass_);
  out.console_added = summarise(console_added_);

  std::size_t in_fps_window = 0;
  std::array<double, kWindowCapacity> recent{};
  std::size_t recent_count = 0;
  for (std::size_t i = 0; i < window_size_; ++i) {
    const Presentation& p = window_[(window_next_ + kWindowCapacity - 1 - i) % kWindowCapacity];
    const std::int64_t age_ns = now_steady_ns - p.steady_ns;
    if (age_ns >= kRecentWindowNs) break;  // newest first: the rest are older
    if (age_ns < 0) continue;              // after `now`: not yet
    if (age_ns < kFpsWindowNs) ++in_fps_window;
    if (p.glass_to_glass >= 0.0) recent[recent_count++] = p.glass_to_glass;
  }
  if (recent_count > 0) {
    std::sort(recent.begin(), recent.begin() + static_cast<std::ptrdiff_t>(recent_count));
    out.recent_glass_to_glass = LatencySummary{recent_count, nearest_rank(recent.data(), recent_count, 0.50),
                                               nearest_rank(recent.data(), recent_count, 0.99),
                                               recent[recent_count - 1]};
  }

  if (first_presented_ns_) {
    const std::int64_t since_first_ns = now_steady_ns - *first_presented_ns_;
    if (since_first_ns >= kFpsWindowNs) {
      out.fps = static_cast<double>(in_fps_window) / seconds(kFpsWindowNs);
    } else if (since_first_ns > 0 && in_fps_window >= 2) {
      out.fps = static_cast<double>(in_fps_window - 1) / seconds(since_first_ns);
    }
    out.last_presented_age = std::max(0.0, seconds(now_steady_ns - last_new_presented_ns_));
    out.frozen = repeat_on_screen_ || out.last_presented_age > freeze_after_;
  }
  return out;
}

}  // namespace lapsurgie::video
