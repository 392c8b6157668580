#pragma once
// A fixed-rate cycle with absolute deadlines (teleop.md "Loop"): cycle k is
// due at start + k/rate; it records each cycle's lateness (start − due) and
// compute time, and counts missed deadlines (a cycle that ends after the next
// one is due). After a miss it skips to the next future deadline instead of
// bursting to catch up.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>

#include "lapsurgie/teleop/latency_histogram.hpp"
#include "lapsurgie/teleop/loop_clock.hpp"

namespace lapsurgie::teleop {

struct CycleTiming {
  std::uint64_t index = 0;
  double due = 0.0;       ///< s, the absolute deadline this cycle was scheduled for
  double started = 0.0;   ///< s
  double lateness = 0.0;  ///< started − due, s
};

struct LoopStatistics {
  std::uint64_t cycles = 0;
  std::uint64_t missed_deadlines = 0;
  LatencyHistogram lateness;  ///< s
  LatencyHistogram compute;   ///< s
};

class FixedRateLoop {
 public:
  /// `rate_hz` > 0; the clock must outlive the loop.
  FixedRateLoop(LoopClock& clock, double rate_hz);

  /// Runs `cycle` until `stop` is set or `max_cycles` ran (whichever first).
  /// `cycle` runs on the calling thread; use LoopThread for its own thread.
  void run(const std::function<void(const CycleTiming&)>& cycle, const std::atomic<bool>& stop,
           std::optional<std::uint64_t> max_cycles = std::nullopt);

  [[nodiscard]] const LoopStatistics& statistics() const { return statistics_; }
  [[nodiscard]] double period() const { return period_; }
  /// Moves every later deadline by `seconds` (negative: earlier). Call from
  /// the cycle; keep it a small fraction of the period (see PhaseAligner).
  void shift_phase(double seconds) { phase_ += seconds; }

 private:
  LoopClock& clock_;
  double period_;
  double phase_ = 0.0;  ///< s, added to every deadline
  LoopStatistics statistics_;
};

}  // namespace lapsurgie::teleop
