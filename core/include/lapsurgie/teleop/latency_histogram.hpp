#pragma once
// Fixed-size histogram of durations for percentiles in a real-time loop: no
// allocation after construction, O(1) insert. 1 µs bins up to 20 ms; longer
// durations land in an overflow bin reported as the largest value seen.

#include <array>
#include <cstdint>

namespace lapsurgie::teleop {

class LatencyHistogram {
 public:
  static constexpr double kBinWidth = 1e-6;  // s
  static constexpr std::size_t kBins = 20000;

  void add(double seconds) noexcept;
  /// The q-quantile (0 ≤ q ≤ 1) in seconds, to the bin width; 0 when empty.
  [[nodiscard]] double quantile(double q) const noexcept;
  [[nodiscard]] double max() const noexcept { return max_; }
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }

 private:
  std::array<std::uint32_t, kBins + 1> bins_{};
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

}  // namespace lapsurgie::teleop
