#include "lapsurgie/video/frame_latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace lapsurgie::video {

FrameLatencyHistogram::FrameLatencyHistogram() : bins_(kBins + 1, 0) {}

void FrameLatencyHistogram::add(double seconds) noexcept {
  if (!std::isfinite(seconds)) return;
  const double clamped = std::max(seconds, 0.0);
  const auto bin = static_cast<std::size_t>(std::min(clamped / kBinWidth, static_cast<double>(kBins)));
  ++bins_[bin];
  ++count_;
  max_ = std::max(max_, clamped);
}

double FrameLatencyHistogram::quantile(double q) const noexcept {
  if (count_ == 0) return 0.0;
  const auto rank = std::max<std::uint64_t>(
      static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_))), 1);
  std::uint64_t seen = 0;
  for (std::size_t bin = 0; bin < bins_.size(); ++bin) {
    seen += bins_[bin];
    if (seen >= rank) {
      return bin == kBins ? max_ : std::min(static_cast<double>(bin + 1) * kBinWidth, max_);
    }
  }
  return max_;
}

}  // namespace lapsurgie::video
