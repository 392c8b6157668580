#pragma once
// Fixed-size histogram of video latencies for percentiles: 0.1 ms bins up to
// 2 s (glass-to-glass latencies of 30–200 ms are normal; the teleop loop's
// 1 µs / 20 ms histogram would overflow). Longer durations land in an
// overflow bin reported as the largest value seen. Allocates once, in the
// constructor; O(1) insert.

#include <cstdint>
#include <vector>

namespace lapsurgie::video {

class FrameLatencyHistogram {
 public:
  static constexpr double kBinWidth = 1e-4;  ///< s
  static constexpr std::size_t kBins = 20000;  ///< × kBinWidth = 2 s

  FrameLatencyHistogram();

  /// Adds a duration in s; negative values count as 0, non-finite ones are ignored.
  void add(double seconds) noexcept;
  /// The q-quantile (0 ≤ q ≤ 1, nearest rank) in s: the upper edge of its
  /// bin, never above the largest value seen; 0 when empty.
  [[nodiscard]] double quantile(double q) const noexcept;
  [[nodiscard]] double max() const noexcept { return max_; }
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }

 private:
  std::vector<std::uint32_t> bins_;  // kBins + 1 (overflow)
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

}  // namespace lapsurgie::video
