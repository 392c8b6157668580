#pragma once
// The thread a simulated master streams from (scripted, interactive): it
// runs at the input-stream real-time priority, sleeps until deadlines
// and wakes at once on stop(); no sink call happens after stop() returns.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "lapsurgie/teleop/realtime.hpp"

namespace lapsurgie::devices::detail {

class StreamThread {
 public:
  using Clock = std::chrono::steady_clock;

  ~StreamThread() { stop(); }

  [[nodiscard]] bool started() const { return thread_.joinable(); }

  /// Runs `body` in the thread; `body` returns when wait_until says stop.
  void start(std::function<void()> body) {
    stopping_ = false;
    thread_ = std::thread([body = std::move(body)] {
      // Like an MTM's driver: a stream the supervisor calls stale after 20 ms
      // must not wait behind the GUI's painting (best effort without the right).
      teleop::make_current_thread_realtime(teleop::kInputStreamPriority);
      body();
    });
  }

  void stop() {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  /// Sleeps until `deadline`; false when stopping.
  bool wait_until(Clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    return !wake_.wait_until(lock, deadline, [this] { return stopping_; });
  }

  static Clock::duration period_of(double rate_hz) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace lapsurgie::devices::detail
