#include "video/source_health.hpp"

#include "lapsurgie/devices/internal_error.hpp"

#include <algorithm>

namespace lapsurgie::devices::video::detail {

namespace {
std::string milliseconds(std::int64_t ns) { return std::to_string((ns + 500'000) / 1'000'000) + " ms"; }
}  // namespace

void SourceHealth::enable(std::function<void(const SourceEvent&)> on_event) {
  const std::lock_guard emit_lock(emit_mutex_);
  on_event_ = std::move(on_event);
}

void SourceHealth::disable() {
  const std::lock_guard emit_lock(emit_mutex_);
  on_event_ = nullptr;
}

void SourceHealth::deliver(const Pending& pending) {
  if (!on_event_) return;
  // The owner's callback, on a streaming or supervisor thread: a boundary.
  for (const auto* event : {&pending.first, &pending.second}) {
    if (*event) run_guarded("video source event callback", [&] { on_event_(**event); });
  }
}

void SourceHealth::on_started(std::int64_t now_ns, const std::string& message) {
  const std::lock_guard emit_lock(emit_mutex_);
  {
    const std::lock_guard lock(mutex_);
    state_ = State::started;
    started_ns_ = now_ns;
  }
  deliver({SourceEvent{SourceEventKind::started, now_ns, message}, std::nullopt});
}

void SourceHealth::on_frame(std::int64_t now_ns, const StreamFormat& format) {
  const std::lock_guard emit_lock(emit_mutex_);
  Pending pending;
  {
    const std::lock_guard lock(mutex_);
    ++counters_.frames;
    const State before = state_;
    const std::int64_t gap_ns = now_ns - std::max(last_frame_ns_, started_ns_);
    last_frame_ns_ = now_ns;
    stale_since_fresh_ = 0;
    if (before != State::streaming) {
      state_ = State::streaming;
      std::string message = "first frame, " + to_string(format);
      if (recovering_) {
        message = "recovered: frames again after the loss, " + to_string(format);
      } else if (before == State::stalled) {
        message = "frames again after " + milliseconds(gap_ns) + " without one";
      }
      recovering_ = false;
      pending.first = SourceEvent{SourceEventKind::streaming, now_ns, message};
    }
    if (format_ && *format_ != format) {
      ++counters_.format_changes;
      pending.second = SourceEvent{SourceEventKind::format_changed, now_ns,
                                   "format changed from " + to_string(*format_) + " to " + to_string(format)};
    }
    format_ = format;
  }
  deliver(pending);
}

bool SourceHealth::reject_stale(std::int64_t age_ns) {
  if (age_ns <= stall_timeout_ns_) return false;
  const std::lock_guard lock(mutex_);
  ++counters_.stale_frames;
  ++stale_since_fresh_;
  last_stale_age_ns_ = age_ns;
  return true;
}

std::int64_t SourceHealth::check_stall(std::int64_t now_ns) {
  const std::lock_guard emit_lock(emit_mutex_);
  Pending pending;
  {
    const std::lock_guard lock(mutex_);
    if (state_ != State::started && state_ != State::streaming) return stall_timeout_ns_;
    const std::int64_t since_ns = now_ns - std::max(last_frame_ns_, started_ns_);
    // A (re)started stream needs its first key frame (one a second from our
    // senders) before anything decodes: that wait is not a stall.
    const bool had_frame = last_frame_ns_ > started_ns_;
    const std::int64_t timeout_ns = had_frame ? stall_timeout_ns_ : std::max(stall_timeout_ns_, kFirstFrameTimeoutNs);
    if (since_ns < timeout_ns) return timeout_ns - since_ns;
    state_ = State::stalled;
    ++counters_.stalls;
    std::string message =
        (last_frame_ns_ > started_ns_ ? "no frame for " : "no first frame after ") + milliseconds(since_ns);
    if (stale_since_fresh_ > 0) {
      message += " (" + std::to_string(stale_since_fresh_) + " frames came too old to show as live, the last " +
                 milliseconds(last_stale_age_ns_) + " old)";
    }
    pending.first = SourceEvent{SourceEventKind::stalled, now_ns, message};
  }
  deliver(pending);
  return stall_timeout_ns_;
}

void SourceHealth::on_lost(std::int64_t now_ns, const std::string& message) {
  const std::lock_guard emit_lock(emit_mutex_);
  {
    const std::lock_guard lock(mutex_);
    // A failed restart attempt of a source already lost is not a new loss.
    if (state_ == State::lost) return;
    state_ = State::lost;
    recovering_ = true;
    ++counters_.losses;
  }
  deliver({SourceEvent{SourceEventKind::lost, now_ns, message}, std::nullopt});
}

void SourceHealth::on_restart() {
  const std::lock_guard lock(mutex_);
  ++counters_.restarts;
}

void SourceHealth::fill(SourceCounters& counters) const {
  const std::lock_guard lock(mutex_);
  counters.frames = counters_.frames;
  counters.stalls = counters_.stalls;
  counters.losses = counters_.losses;
  counters.restarts = counters_.restarts;
  counters.format_changes = counters_.format_changes;
  counters.stale_frames = counters_.stale_frames;
}

}  // namespace lapsurgie::devices::video::detail
