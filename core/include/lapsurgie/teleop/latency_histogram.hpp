#pragma once
// Latencies of the real-time loop for percentiles: 1 µs bins up to 20 ms;
// longer durations land in the overflow bin reported as the largest value seen.

#include "lapsurgie/common/duration_histogram.hpp"

namespace lapsurgie::teleop {

using LatencyHistogram = DurationHistogram<1'000, 20'000>;

}  // namespace lapsurgie::teleop
