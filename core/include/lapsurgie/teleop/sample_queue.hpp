#pragma once
// A fixed-capacity FIFO of master samples between two loop cycles: every
// sample that arrived is validated in order (an invalid one must fault the
// arm even when a good one follows within the same cycle, and the jump check
// compares consecutive samples). No allocation; when full, the oldest is
// dropped and counted (the loop has stalled: staleness takes over).

#include <array>
#include <cstddef>
#include <cstdint>

#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::teleop {

class SampleQueue {
 public:
  static constexpr std::size_t kCapacity = 16;

  void push(const MasterSample& sample) noexcept {
    if (size_ == kCapacity) {
      ++dropped_;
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
  /// Appends `other`'s samples in order (dropping the oldest when full).
  void append(const SampleQueue& other) noexcept {
    for (std::size_t i = 0; i < other.size(); ++i) push(other[i]);
    dropped_ += other.dropped_;
  }
  /// Samples dropped because the queue was full, since construction.
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_; }

 private:
  std::array<MasterSample, kCapacity> samples_{};
  std::size_t begin_ = 0;
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace lapsurgie::teleop
