#pragma once
// The recorder's bounded multi-producer queue: producers (DDS threads, the
// loop's master observer, the journal, the video source) append under a
// mutex held only for a push_back; the writer thread swaps the whole
// batch out. Full: the item is dropped and counted, the producer never waits.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <utility>
#include <vector>

namespace lapsurgie::devices::recording {

template <typename T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity) : capacity_(capacity) { items_.reserve(1024); }

  /// False (and counted) when full.
  bool push(T&& item) {
    const std::lock_guard lock(mutex_);
    if (items_.size() >= capacity_) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    items_.push_back(std::move(item));
    return true;
  }
  /// Everything queued, oldest first, into `out` (cleared first).
  void take(std::vector<T>& out) {
    out.clear();
    const std::lock_guard lock(mutex_);
    std::swap(out, items_);
  }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }

 private:
  const std::size_t capacity_;
  std::mutex mutex_;
  std::vector<T> items_;
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace lapsurgie::devices::recording
