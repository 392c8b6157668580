#pragma once
// Keeps a fixed-rate loop's cycles just behind the master stream. With a
// free-running loop at the master's rate, a sample waits for the next cycle
// by whatever phase the two clocks happen to have — up to a whole period
// (1 ms at 1 kHz), for ever. The aligner measures how long the newest sample
// waited (lag = cycle start − its arrival) and nudges the loop's phase so
// that the lag settles at a small target, like a first-order phase-locked
// loop. The rate never changes; each nudge is bounded, so a deadline is
// never skipped by it and a jittery stream only jitters the phase a little.

namespace lapsurgie::teleop {

struct PhaseAlignerOptions {
  double target_lag = 300e-6;  ///< s: room for the arrival jitter (bench: 150 µs left a 1 % tail a period late)
  double gain = 0.1;           ///< fraction of the error corrected per cycle
  double max_step_fraction = 0.05;  ///< largest nudge, as a fraction of the period
};

class PhaseAligner {
 public:
  PhaseAligner(double period, PhaseAlignerOptions options = {});

  /// The phase shift (s, negative: earlier) to apply to the next deadlines,
  /// given this cycle's start and the arrival of the newest sample it took
  /// (loop clock). 0 when the sample is not from the last period.
  [[nodiscard]] double correction(double cycle_start, double newest_arrival) const;

 private:
  double period_;
  PhaseAlignerOptions options_;
};

}  // namespace lapsurgie::teleop
