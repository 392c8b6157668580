#include "lapsurgie/teleop/phase_aligner.hpp"

#include <algorithm>
#include <cmath>

namespace lapsurgie::teleop {

PhaseAligner::PhaseAligner(double period, PhaseAlignerOptions options)
    : period_(period), options_(options) {}

double PhaseAligner::correction(double cycle_start, double newest_arrival) const {
  const double lag = cycle_start - newest_arrival;
  // Older than a period: no sample arrived since the last cycle (a slower
  // master, or none); nothing to align to this time.
  if (!(std::isfinite(lag) && lag >= 0.0 && lag < period_)) return 0.0;
  const double max_step = options_.max_step_fraction * period_;
  return std::clamp(-options_.gain * (lag - options_.target_lag), -max_step, max_step);
}

}  // namespace lapsurgie::teleop
