#pragma once
// The servo finger that opens and closes an instrument's jaw (architecture:
// "a servo finger opens and closes each jaw (0–60°)"): it moves toward the
// commanded opening at a constant speed and stops there.

namespace lapsurgie::sim {

class JawServo {
 public:
  /// Closed (0 rad) at rest. `jaw_max` (rad) ≥ 0 and `speed` (rad/s) > 0,
  /// else std::invalid_argument.
  JawServo(double jaw_max, double speed, double start = 0.0);

  /// A validated opening in [0, jaw_max] (clamped into it).
  void set_target(double jaw);
  /// Moves for `dt` seconds toward the target; returns the opening.
  double step(double dt);

  [[nodiscard]] double value() const { return jaw_; }
  [[nodiscard]] double target() const { return target_; }
  [[nodiscard]] double jaw_max() const { return jaw_max_; }

 private:
  double jaw_max_;
  double speed_;
  double jaw_;
  double target_;
};

}  // namespace lapsurgie::sim
