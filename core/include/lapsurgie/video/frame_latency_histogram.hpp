#pragma once
// Video latencies for percentiles: 0.1 ms bins up to 2 s (glass-to-glass
// latencies of 30–200 ms are normal; the loop's 1 µs / 20 ms histogram would
// overflow); longer durations land in the overflow bin reported as the
// largest value seen.

#include "lapsurgie/common/duration_histogram.hpp"

namespace lapsurgie::video {

using FrameLatencyHistogram = DurationHistogram<100'000, 20'000>;

}  // namespace lapsurgie::video
