#include "lapsurgie/teleop/loop_clock.hpp"

#include <cerrno>
#include <cmath>
#include <ctime>

namespace lapsurgie::teleop {

double MonotonicClock::now() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void MonotonicClock::sleep_until(double deadline) {
  const double wake = deadline - spin_margin_;
  timespec ts{};
  const double whole = std::floor(wake);
  ts.tv_sec = static_cast<time_t>(whole);
  ts.tv_nsec = static_cast<long>((wake - whole) * 1e9);
  // Restart after signals: the deadline is absolute, so nothing drifts.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  while (spin_margin_ > 0.0 && now() < deadline) {
  }
}

}  // namespace lapsurgie::teleop
