#pragma once
// Fixed-size histogram of durations for percentiles: BinWidthNs-wide bins,
// Bins of them, and an overflow bin reported as the largest value seen. No
// allocation, O(1) insert: fit for a real-time loop. The loop's latencies
// and the video path's use it with their own bin widths and ranges.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace lapsurgie {

template <std::int64_t BinWidthNs, std::size_t Bins>
class DurationHistogram {
 public:
  static constexpr double kBinWidth = static_cast<double>(BinWidthNs) / 1e9;  ///< s
  static constexpr std::size_t kBins = Bins;

  /// Adds a duration in s; negative values count as 0, non-finite ones are ignored.
  void add(double seconds) noexcept {
    if (!std::isfinite(seconds)) return;
    const double clamped = std::max(seconds, 0.0);
    const auto bin = static_cast<std::size_t>(std::min(clamped / kBinWidth, static_cast<double>(kBins)));
    ++bins_[bin];
    ++count_;
    max_ = std::max(max_, clamped);
  }

  /// The q-quantile (0 ≤ q ≤ 1, nearest rank) in s: the upper edge of its
  /// bin, never above the largest value seen; 0 when empty.
  [[nodiscard]] double quantile(double q) const noexcept {
    if (count_ == 0) return 0.0;
    const auto rank = std::max<std::uint64_t>(
        static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_))), 1);
    std::uint64_t seen = 0;
    for (std::size_t bin = 0; bin < bins_.size(); ++bin) {
      seen += bins_[bin];
      if (seen >= rank) return bin == kBins ? max_ : std::min(static_cast<double>(bin + 1) * kBinWidth, max_);
    }
    return max_;
  }

  [[nodiscard]] double max() const noexcept { return max_; }
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }

 private:
  std::array<std::uint32_t, Bins + 1> bins_{};  // the last one is the overflow
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

}  // namespace lapsurgie
