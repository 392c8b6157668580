#include "lapsurgie/sim/jaw_servo.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lapsurgie::sim {

JawServo::JawServo(double jaw_max, double speed, double start)
    : jaw_max_(jaw_max), speed_(speed), jaw_(0.0), target_(0.0) {
  if (!(std::isfinite(jaw_max) && jaw_max >= 0.0)) {
    throw std::invalid_argument("JawServo: jaw_max must be a finite angle >= 0 rad");
  }
  if (!(std::isfinite(speed) && speed > 0.0)) {
    throw std::invalid_argument("JawServo: speed must be a finite number > 0 rad/s");
  }
  jaw_ = target_ = std::clamp(std::isfinite(start) ? start : 0.0, 0.0, jaw_max_);
}

void JawServo::set_target(double jaw) {
  if (std::isfinite(jaw)) target_ = std::clamp(jaw, 0.0, jaw_max_);
}

double JawServo::step(double dt) {
  if (dt > 0.0) {
    const double max_move = speed_ * dt;
    jaw_ += std::clamp(target_ - jaw_, -max_move, max_move);
  }
  return jaw_;
}

}  // namespace lapsurgie::sim
