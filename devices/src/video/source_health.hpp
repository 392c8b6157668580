#pragma once
// A source's health as its events tell it: started → streaming ⇄ stalled,
// lost → (restarts) → started → streaming (recovered), and format changes.
// Serialises the events: one callback at a time, none after disable(). The
// callback runs outside the state lock, so counters() may be called anywhere.

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "lapsurgie/devices/video/stereo_source.hpp"
#include "video/mapped_sample.hpp"

namespace lapsurgie::devices::video::detail {

class SourceHealth {
 public:
  /// Grace for the first frame after a (re)start: the decoder waits for a key frame.
  static constexpr std::int64_t kFirstFrameTimeoutNs = 3'000'000'000;

  explicit SourceHealth(std::int64_t stall_timeout_ns) : stall_timeout_ns_(stall_timeout_ns) {}

  void enable(std::function<void(const SourceEvent&)> on_event);
  void disable();

  /// The pipeline plays (supervisor thread).
  void on_started(std::int64_t now_ns, const std::string& message);
  /// A frame of `format` is about to be delivered (streaming thread).
  void on_frame(std::int64_t now_ns, const StreamFormat& format);
  /// Whether a frame `age_ns` old (its timestamp strip's capture time against
  /// this machine's clock) is too old to be shown as live: older than the
  /// stall timeout. Such a frame is counted and must not be delivered; the
  /// stream stalls if no fresh frame follows (README "Stereo video").
  bool reject_stale(std::int64_t age_ns);
  /// Raises `stalled` when no frame came for the stall timeout; returns the
  /// ns to wait before the next check.
  std::int64_t check_stall(std::int64_t now_ns);
  /// The pipeline failed or ended, or could not be started again.
  void on_lost(std::int64_t now_ns, const std::string& message);
  void on_restart();

  /// Fills frames, stalls, losses, restarts and format_changes.
  void fill(SourceCounters& counters) const;

 private:
  enum class State { idle, started, streaming, stalled, lost };
  /// Events decided under mutex_, delivered under emit_mutex_ only.
  struct Pending {
    std::optional<SourceEvent> first, second;
  };
  void deliver(const Pending& pending);

  const std::int64_t stall_timeout_ns_;
  std::mutex emit_mutex_;  ///< taken before mutex_; held while the callback runs
  mutable std::mutex mutex_;
  std::function<void(const SourceEvent&)> on_event_;
  State state_ = State::idle;
  bool recovering_ = false;  ///< lost since the last frame
  std::int64_t started_ns_ = 0;
  std::int64_t last_frame_ns_ = 0;
  std::uint64_t stale_since_fresh_ = 0;  ///< stale frames since the last fresh one
  std::int64_t last_stale_age_ns_ = 0;
  std::optional<StreamFormat> format_;
  SourceCounters counters_;
};

}  // namespace lapsurgie::devices::video::detail
