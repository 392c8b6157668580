#pragma once
// Where DDS callback threads leave samples for a fixed-rate loop: every
// sample kept in order up to a bound (a stalled loop must not grow memory
// without limit; beyond it the oldest are dropped and counted). Posting
// takes a mutex briefly; the loop takes everything with try_lock and never
// waits (what it misses it takes next cycle).

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <utility>
#include <vector>

namespace lapsurgie::app {

template <typename T, std::size_t Capacity>
class BoundedQueue {
 public:
  static constexpr std::size_t kCapacity = Capacity;

  BoundedQueue() { pending_.reserve(Capacity); }

  void post(T item) {
    const std::lock_guard lock(mutex_);
    if (pending_.size() >= Capacity) {
      pending_.erase(pending_.begin());
      ++dropped_;
    }
    pending_.push_back(std::move(item));
  }

  /// Swaps the pending items into `into` (which must be empty; its capacity
  /// is reused). False when a poster holds the lock right now.
  bool take(std::vector<T>& into) {
    const std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return false;
    std::swap(into, pending_);
    return true;
  }

  [[nodiscard]] std::uint64_t dropped() const {
    const std::lock_guard lock(mutex_);
    return dropped_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<T> pending_;
  std::uint64_t dropped_ = 0;
};

}  // namespace lapsurgie::app
