#include "lapsurgie/teleop/grasper.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lapsurgie::teleop {
namespace {

bool positive_finite(double value) { return std::isfinite(value) && value > 0.0; }

}  // namespace

Grasper::Grasper(const GrasperConfig& config, double jaw_max) : config_(config), jaw_max_(jaw_max) {
  const double span = config.g_max - config.g_zero;
  if (!std::isfinite(config.g_zero) || !std::isfinite(config.g_max) || !std::isfinite(span) ||
      span == 0.0) {
    throw std::invalid_argument("Grasper: g_zero and g_max must be finite and differ");
  }
  if (!positive_finite(jaw_max) || !positive_finite(config.jaw_rate) ||
      !positive_finite(config.jaw_rate_slow) || !std::isfinite(config.slow_period) ||
      config.slow_period < 0.0) {
    throw std::invalid_argument("Grasper: jaw_max, jaw rates must be > 0 and slow_period ≥ 0");
  }
}

double Grasper::jaw_for(double g) const {
  if (!std::isfinite(g)) return jaw_;
  const double fraction = (g - config_.g_zero) / (config_.g_max - config_.g_zero);
  return std::clamp(fraction, 0.0, 1.0) * jaw_max_;
}

double Grasper::update(double g, double t) {
  if (!std::isfinite(t)) return jaw_;
  if (!have_time_) {
    have_time_ = true;
    t_last_ = t;
    return jaw_;
  }
  if (!(t > t_last_)) return jaw_;  // time must advance; a repeat or a step back holds
  const double step = allowed_step(t_last_, t);
  t_last_ = t;
  if (!std::isfinite(g)) return jaw_;
  const double wanted = jaw_for(g);
  jaw_ = std::clamp(wanted, jaw_ - step, jaw_ + step);
  return jaw_;
}

void Grasper::restart_slow(double t) {
  if (!std::isfinite(t)) return;
  have_slow_ = true;
  t_slow_end_ = t + config_.slow_period;
}

void Grasper::reset(double jaw, double t) {
  if (std::isfinite(jaw)) jaw_ = std::clamp(jaw, 0.0, jaw_max_);
  if (std::isfinite(t)) {
    have_time_ = true;
    t_last_ = t;
  }
}

bool Grasper::slow_at(double t) const { return have_slow_ && t < t_slow_end_; }

double Grasper::allowed_step(double t0, double t1) const {
  // Integrate the rate over [t0, t1] so a cycle straddling the end of the
  // slow window gets the slow rate only for the part inside it.
  if (!have_slow_) return config_.jaw_rate * (t1 - t0);
  const double slow_end = std::clamp(t_slow_end_, t0, t1);
  return config_.jaw_rate_slow * (slow_end - t0) + config_.jaw_rate * (t1 - slow_end);
}

}  // namespace lapsurgie::teleop
