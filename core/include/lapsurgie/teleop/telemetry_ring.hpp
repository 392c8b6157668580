#pragma once
// Lock-free single-producer ring of telemetry records. The loop pushes
// without ever waiting; any number of readers copy what they have not seen
// yet, newest `Capacity` at most. Each slot carries a sequence number
// (seqlock): a reader keeps a copy only if the slot was not rewritten while
// it copied, so it never sees a torn record. Old records are overwritten:
// a slow reader loses history, never blocks the writer.
//
// The record's bytes are copied through 8-byte atomic words (release on
// store, acquire on load): a plain memcpy racing the writer would be a data
// race, undefined in C++ and reported by ThreadSanitizer, and fences are
// not modelled by it. On x86 these are ordinary moves.

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <optional>
#include <type_traits>
#include <vector>

namespace lapsurgie::teleop {

template <typename Record, std::size_t Capacity>
class TelemetryRing {
  static_assert(std::is_trivially_copyable_v<Record>, "records are copied byte-wise");
  static_assert(Capacity > 0 && (Capacity & (Capacity - 1)) == 0, "capacity must be a power of 2");

 public:
  /// Producer only (the loop thread). Wait-free.
  void push(const Record& record) noexcept {
    const std::uint64_t index = written_.load(std::memory_order_relaxed);
    Slot& slot = slots_[index & (Capacity - 1)];
    slot.sequence.store(2 * index + 1, std::memory_order_relaxed);  // odd: being written
    // release per word: a reader that sees a new word then sees the odd sequence.
    const auto* bytes = reinterpret_cast<const unsigned char*>(&record);
    for (std::size_t w = 0; w < kWords; ++w) {
      std::uint64_t word = 0;
      std::memcpy(&word, bytes + w * 8, word_size(w));
      slot.words[w].store(word, std::memory_order_release);
    }
    slot.sequence.store(2 * index + 2, std::memory_order_release);
    written_.store(index + 1, std::memory_order_release);
  }

  /// Appends to `out` every record with index ≥ `cursor` still in the ring
  /// and moves `cursor` past the newest. Returns how many were lost to
  /// overwriting since the last call.
  std::uint64_t read_since(std::uint64_t& cursor, std::vector<Record>& out) const {
    const std::uint64_t end = written_.load(std::memory_order_acquire);
    std::uint64_t begin = cursor;
    std::uint64_t lost = 0;
    if (end - begin > Capacity) {
      lost = end - Capacity - begin;
      begin = end - Capacity;
    }
    for (std::uint64_t index = begin; index < end; ++index) {
      const Slot& slot = slots_[index & (Capacity - 1)];
      const std::uint64_t before = slot.sequence.load(std::memory_order_acquire);
      Record copy;
      auto* bytes = reinterpret_cast<unsigned char*>(&copy);
      for (std::size_t w = 0; w < kWords; ++w) {
        const std::uint64_t word = slot.words[w].load(std::memory_order_acquire);
        std::memcpy(bytes + w * 8, &word, word_size(w));
      }
      const std::uint64_t after = slot.sequence.load(std::memory_order_relaxed);
      if (before == 2 * index + 2 && after == before) {
        out.push_back(copy);
      } else {
        ++lost;  // overwritten while we looked
      }
    }
    cursor = end;
    return lost;
  }

  /// The newest record, if one was pushed and could be read intact.
  [[nodiscard]] std::optional<Record> latest() const {
    const std::uint64_t end = written_.load(std::memory_order_acquire);
    if (end == 0) return std::nullopt;
    std::uint64_t cursor = end - 1;
    std::vector<Record> out;
    out.reserve(1);
    read_since(cursor, out);
    if (out.empty()) return std::nullopt;
    return out.back();
  }

  /// Records pushed so far.
  [[nodiscard]] std::uint64_t written() const { return written_.load(std::memory_order_acquire); }

 private:
  static constexpr std::size_t kWords = (sizeof(Record) + 7) / 8;
  /// Bytes of the record in word `w` (the last word may be partial).
  static constexpr std::size_t word_size(std::size_t w) {
    return w + 1 < kWords ? 8 : sizeof(Record) - 8 * (kWords - 1);
  }
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
  struct Slot {
    std::atomic<std::uint64_t> sequence{0};
    std::array<std::atomic<std::uint64_t>, kWords> words{};
  };
  std::array<Slot, Capacity> slots_{};
  std::atomic<std::uint64_t> written_{0};
};

}  // namespace lapsurgie::teleop
