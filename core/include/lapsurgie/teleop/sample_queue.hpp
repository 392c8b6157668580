#pragma once
// A fixed-capacity FIFO of master samples between two loop cycles: every
// sample that arrived is validated in order (an invalid one must fault the
// arm even when a good one follows within the same cycle, and the jump check
// compares consecutive samples). No allocation; when full, the oldest is
// dropped (the loop has stalled for 16 samples: staleness takes over).

#include <array>
#include <cstddef>

#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::teleop {

class SampleQueue {
 public:
  static constexpr std::size_t kCapacity = 16;

  void push(const MasterSample& sample) noexcept {
    if (size_ == kCapacity) {
      begin_ = (begin_ + 1) % kCapacity;
      --size_;
    }
    samples_[(begin_ + size_) % kCapacity] = sample;
    ++size_;
  }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  /// The i-th oldest sample, i < size().
  [[nodiscard]] const MasterSample& operator[](std::size_t i) const noexcept {
    return samples_[(begin_ + i) % kCapacity];
  }
  void clear() noexcept {
    begin_ = 0;
    size_ = 0;
  }

 private:
  std::array<MasterSample, kCapacity> samples_{};
  std::size_t begin_ = 0;
  std::size_t size_ = 0;
};

}  // namespace lapsurgie::teleop
