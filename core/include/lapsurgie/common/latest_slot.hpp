#pragma once
// A single-producer / single-consumer "latest value" slot: a triple buffer
// whose three buffers change owner by one atomic exchange of an index. The
// producer always has a buffer of its own to write (it never waits for the
// consumer), the consumer always reads a buffer nobody writes (it never sees
// a half-written value), and the newest value wins: a value the consumer did
// not take before the next one was committed is overwritten (the commit says
// so). Neither side locks, allocates (beyond T's own copy) or makes a system
// call, so a real-time thread can hand values to a slower one.
//
// One producer thread and one consumer thread (they may change over time
// when the hand-over between them is synchronised). T's copy should not
// allocate for the producer to stay allocation-free: trivially copyable
// types are the intended use.

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace lapsurgie {

template <typename T>
class LatestSlot {
  static_assert(std::is_default_constructible_v<T> && std::is_copy_assignable_v<T>,
                "LatestSlot needs a default-constructible, copy-assignable value");

 public:
  LatestSlot() = default;
  LatestSlot(const LatestSlot&) = delete;
  LatestSlot& operator=(const LatestSlot&) = delete;

  // ---- producer ---------------------------------------------------------------
  /// The producer's own buffer, to fill in place before commit(). Its
  /// content is whatever an earlier value left there.
  [[nodiscard]] T& write_buffer() noexcept { return buffers_[back_]; }
  /// Makes the write buffer the newest value. Returns true when it replaced a
  /// value the consumer never took (that value is lost: the newest wins).
  bool commit() noexcept {
    // release: the writes to the buffer are seen before the index is;
    // acquire: the consumer's reads of the buffer we get back are finished.
    const std::uint32_t previous = shared_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = previous & kIndexMask;
    return (previous & kFresh) != 0;
  }
  /// write_buffer() = value; commit().
  bool write(const T& value) noexcept(std::is_nothrow_copy_assignable_v<T>) {
    write_buffer() = value;
    return commit();
  }

  // ---- consumer ---------------------------------------------------------------
  /// The newest committed value if one was committed since the last take,
  /// else null. The pointer stays valid (and its value unchanged) until the
  /// next take().
  [[nodiscard]] const T* take() noexcept {
    if ((shared_.load(std::memory_order_relaxed) & kFresh) == 0) return nullptr;
    // Only the consumer clears kFresh, so the value is still there to take.
    const std::uint32_t previous = shared_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndexMask;
    return &buffers_[front_];
  }
  /// Whether take() would return a value (consumer; a hint for others).
  [[nodiscard]] bool has_new() const noexcept {
    return (shared_.load(std::memory_order_acquire) & kFresh) != 0;
  }

 private:
  static constexpr std::uint32_t kIndexMask = 0x3;
  static constexpr std::uint32_t kFresh = 0x4;  ///< the shared buffer holds an untaken value
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);

  // Each side's index on its own cache line, so that the two threads do not
  // share one for anything but the exchange.
  std::array<T, 3> buffers_{};
  alignas(64) std::uint32_t back_ = 0;             ///< producer only
  alignas(64) std::atomic<std::uint32_t> shared_{1};  ///< index | kFresh
  alignas(64) std::uint32_t front_ = 2;            ///< consumer only
};

}  // namespace lapsurgie
