#include "lapsurgie/teleop/fixed_rate_loop.hpp"

#include <cmath>
#include <stdexcept>

namespace lapsurgie::teleop {

FixedRateLoop::FixedRateLoop(LoopClock& clock, double rate_hz) : clock_(clock), period_(0.0) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) {
    throw std::invalid_argument("loop rate must be a positive number of Hz");
  }
  period_ = 1.0 / rate_hz;
}

void FixedRateLoop::run(const std::function<void(const CycleTiming&)>& cycle,
                        const std::atomic<bool>& stop, std::optional<std::uint64_t> max_cycles) {
  const double origin = clock_.now();
  std::uint64_t slot = 0;  // deadline number: origin + slot · period
  while (!stop.load(std::memory_order_acquire) &&
         (!max_cycles || statistics_.cycles < *max_cycles)) {
    const double due = origin + phase_ + static_cast<double>(slot) * period_;
    clock_.sleep_until(due);
    CycleTiming timing;
    timing.index = statistics_.cycles;
    timing.due = due;
    timing.started = clock_.now();
    timing.lateness = timing.started - due;
    cycle(timing);
    const double finished = clock_.now();
    statistics_.lateness.add(timing.lateness);
    statistics_.compute.add(finished - timing.started);
    ++statistics_.cycles;

    // The next deadline is the first one still ahead; every one passed over
    // is a missed deadline. (This cycle's deadline as shifted by the cycle,
    // if it moved the phase.)
    const double shifted_due = origin + phase_ + static_cast<double>(slot) * period_;
    ++slot;
    if (finished > shifted_due + period_) {
      const auto overrun = static_cast<std::uint64_t>(std::floor((finished - shifted_due) / period_));
      statistics_.missed_deadlines += overrun;
      slot += overrun;
    }
  }
}

}  // namespace lapsurgie::teleop
