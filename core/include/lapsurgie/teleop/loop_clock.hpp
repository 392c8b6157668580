#pragma once
// The loop's notion of time, injectable: the real monotonic clock with
// absolute-deadline sleeps (clock_nanosleep), or a manual clock with which
// tests and the replay run deterministically and faster than real time.

namespace lapsurgie::teleop {

class LoopClock {
 public:
  virtual ~LoopClock() = default;
  /// Seconds on this clock.
  [[nodiscard]] virtual double now() const = 0;
  /// Returns at `deadline` (or at once when it has passed).
  virtual void sleep_until(double deadline) = 0;
};

/// CLOCK_MONOTONIC; sleeps to absolute deadlines so errors do not accumulate.
/// With a spin margin it sleeps to `deadline − margin` and spins the rest,
/// trading that much CPU per cycle for wake-ups on time where the kernel's
/// (or a virtual machine's) timer is late.
class MonotonicClock final : public LoopClock {
 public:
  explicit MonotonicClock(double spin_margin = 0.0) : spin_margin_(spin_margin) {}
  [[nodiscard]] double now() const override;
  void sleep_until(double deadline) override;

 private:
  double spin_margin_;
};

/// Time that moves only when told: sleep_until jumps to the deadline, and
/// `advance` models the compute time of a cycle.
class ManualClock final : public LoopClock {
 public:
  explicit ManualClock(double start = 0.0) : now_(start) {}
  [[nodiscard]] double now() const override { return now_; }
  void sleep_until(double deadline) override {
    if (deadline > now_) now_ = deadline;
  }
  void advance(double seconds) { now_ += seconds; }

 private:
  double now_;
};

}  // namespace lapsurgie::teleop
