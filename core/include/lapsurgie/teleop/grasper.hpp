#pragma once
// Master gripper → instrument jaw (teleop.md, "Grasper"):
//   jaw = clamp((g − g_zero) / (g_max − g_zero), 0, 1) · jaw_max
// rate-limited to jaw_rate, and to jaw_rate_slow for slow_period after engage
// or clutch release (dVRK: the jaw eases in instead of snapping to the master).
// Pure and deterministic: time is passed in (s, loop clock).

#include "lapsurgie/teleop/config.hpp"

namespace lapsurgie::teleop {

class Grasper {
 public:
  /// jaw_max from the instrument profile (rad). Throws std::invalid_argument for
  /// g_max == g_zero, non-finite values, or non-positive jaw_max / rates.
  Grasper(const GrasperConfig& config, double jaw_max);

  /// The unlimited jaw for master gripper angle g, in [0, jaw_max]; a
  /// non-finite g maps to the current jaw (hold).
  [[nodiscard]] double jaw_for(double g) const;

  /// The rate-limited jaw at time t for master gripper g. A non-finite g, or a
  /// time that does not advance (or is non-finite), holds the current jaw. The
  /// first call after construction or reset() without a time only starts the clock.
  double update(double g, double t);

  /// Starts the slow window: jaw_rate_slow applies until t + slow_period
  /// (from the last update on, if that was before t). Call on engage and on
  /// clutch release.
  void restart_slow(double t);

  /// Sets the current jaw (e.g. the last commanded one on engage) and the clock.
  /// A non-finite jaw is ignored; the jaw is clamped to [0, jaw_max].
  void reset(double jaw, double t);

  [[nodiscard]] double jaw() const { return jaw_; }
  [[nodiscard]] double jaw_max() const { return jaw_max_; }
  /// Whether the slow rate applies at time t.
  [[nodiscard]] bool slow_at(double t) const;

 private:
  /// Largest jaw change allowed between t0 and t1 (t0 < t1), integrating the two rates.
  [[nodiscard]] double allowed_step(double t0, double t1) const;

  GrasperConfig config_;
  double jaw_max_;
  double jaw_ = 0.0;
  bool have_time_ = false;
  double t_last_ = 0.0;
  bool have_slow_ = false;
  double t_slow_end_ = 0.0;
};

}  // namespace lapsurgie::teleop
