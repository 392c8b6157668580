#pragma once
// The fixed-rate loops of lapsurgie-sim and lapsurgie-g1-bridge: a
// teleop::FixedRateLoop in its own thread, real-time where the process may
// have it, and the events its cycles hand to the main thread without ever
// blocking on a reader.

#include <atomic>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "lapsurgie/teleop/fixed_rate_loop.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::app {

/// Events from a loop thread to a reader. The loop offers them and never
/// waits: when the reader holds the lock they wait for the next cycle.
class EventHandover {
 public:
  /// Loop thread only.
  void offer(std::vector<teleop::Event> events);
  /// Any thread: everything handed over so far, in order.
  std::vector<teleop::Event> take();

 private:
  std::vector<teleop::Event> unsent_;  ///< loop thread only
  std::mutex mutex_;
  std::deque<teleop::Event> events_;
};

class LoopThread {
 public:
  /// `rate_hz` > 0; the clock must outlive the thread.
  LoopThread(teleop::LoopClock& clock, double rate_hz) : loop_(clock, rate_hz) {}
  ~LoopThread() { stop(); }
  LoopThread(const LoopThread&) = delete;
  LoopThread& operator=(const LoopThread&) = delete;

  /// Runs `cycle` every period until stop() or request_stop().
  void start(std::function<void(const teleop::CycleTiming&)> cycle);
  /// From the cycle itself: this is the last one.
  void request_stop() { stop_ = true; }
  /// Stops and joins; statistics() is final afterwards.
  void stop();

  /// For the cycle (its phase): FixedRateLoop::shift_phase.
  [[nodiscard]] teleop::FixedRateLoop& loop() { return loop_; }
  [[nodiscard]] const teleop::LoopStatistics& statistics() const { return loop_.statistics(); }
  [[nodiscard]] bool realtime() const { return realtime_; }

 private:
  teleop::FixedRateLoop loop_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> realtime_{false};
  std::thread thread_;
};

}  // namespace lapsurgie::app
