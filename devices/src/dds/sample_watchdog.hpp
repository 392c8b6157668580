#pragma once
// The console's own deadline watchdog for a stream of samples: once a
// channel has had its first sample, every `period` without another one is
// reported (on this class's thread), as DDS's Deadline QoS would. DDS's
// Deadline is request/offered: a reader that requests one refuses every
// writer that offers none, which is what a stock rclcpp publisher does, so
// the readers request none and this watches the samples instead
// (docs/teleop.md "The robot link's deadline").

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

namespace lapsurgie::devices::dds {

template <std::size_t Channels>
class SampleWatchdog {
 public:
  using Clock = std::chrono::steady_clock;

  /// `period` > 0 s. `on_missed(channel)` runs on the watchdog's thread.
  SampleWatchdog(double period, std::function<void(std::size_t)> on_missed)
      : period_ns_(static_cast<std::int64_t>(period * 1e9)), on_missed_(std::move(on_missed)) {
    thread_ = std::thread([this] { run(); });
  }
  ~SampleWatchdog() { stop(); }
  SampleWatchdog(const SampleWatchdog&) = delete;
  SampleWatchdog& operator=(const SampleWatchdog&) = delete;

  /// A sample arrived on `channel` (any thread; no lock).
  void note(std::size_t channel) noexcept { last_ns_[channel].store(now_ns(), std::memory_order_relaxed); }

  /// Joins the thread: no report runs after it returns.
  void stop() {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  static std::int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
  }

  void run() {
    // Checked five times a period: a miss is reported at most a fifth of a
    // period late.
    const auto tick = std::chrono::nanoseconds(std::max<std::int64_t>(period_ns_ / 5, 1'000'000));
    std::array<std::int64_t, Channels> reported_at{};  // 0: not reported since the last sample
    std::unique_lock lock(mutex_);
    while (!wake_.wait_for(lock, tick, [this] { return stopping_; })) {
      const std::int64_t now = now_ns();
      for (std::size_t c = 0; c < Channels; ++c) {
        const std::int64_t last = last_ns_[c].load(std::memory_order_relaxed);
        if (last == 0) continue;  // never heard: the deadline starts with the first sample
        const std::int64_t since = std::max(last, reported_at[c]);
        if (now - since < period_ns_) continue;
        reported_at[c] = now;
        lock.unlock();
        on_missed_(c);
        lock.lock();
        if (stopping_) return;
      }
    }
  }

  const std::int64_t period_ns_;
  std::function<void(std::size_t)> on_missed_;
  std::array<std::atomic<std::int64_t>, Channels> last_ns_{};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace lapsurgie::devices::dds
