// LatestSlot: the newest value wins, overwrites are reported, and a consumer
// on another thread only ever sees whole values, in the order committed.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <random>
#include <thread>

#include "lapsurgie/common/latest_slot.hpp"

namespace lapsurgie {
namespace {

/// A value that tells whether it was copied whole: every word derives from
/// the sequence number.
struct Stamped {
  std::uint64_t sequence = 0;
  std::array<std::uint64_t, 61> words{};  // 496 bytes: many cache lines to tear
};

std::uint64_t word(std::uint64_t sequence, std::size_t k, std::uint64_t key) {
  return (sequence * 0x9E3779B97F4A7C15ull) ^ (key + k);
}

Stamped stamped(std::uint64_t sequence, std::uint64_t key) {
  Stamped value;
  value.sequence = sequence;
  for (std::size_t k = 0; k < value.words.size(); ++k) value.words[k] = word(sequence, k, key);
  return value;
}

bool whole(const Stamped& value, std::uint64_t key) {
  for (std::size_t k = 0; k < value.words.size(); ++k) {
    if (value.words[k] != word(value.sequence, k, key)) return false;
  }
  return true;
}

TEST(LatestSlot, EmptyUntilTheFirstCommit) {
  LatestSlot<int> slot;
  EXPECT_FALSE(slot.has_new());
  EXPECT_EQ(slot.take(), nullptr);
}

TEST(LatestSlot, TakesEachValueOnce) {
  LatestSlot<int> slot;
  EXPECT_FALSE(slot.write(7)) << "nothing was there to overwrite";
  EXPECT_TRUE(slot.has_new());
  const int* taken = slot.take();
  ASSERT_NE(taken, nullptr);
  EXPECT_EQ(*taken, 7);
  EXPECT_EQ(slot.take(), nullptr) << "taken already";
}

TEST(LatestSlot, NewestWinsAndOverwritesAreReported) {
  LatestSlot<int> slot;
  EXPECT_FALSE(slot.write(1));
  EXPECT_TRUE(slot.write(2)) << "1 was never taken";
  EXPECT_TRUE(slot.write(3));
  const int* taken = slot.take();
  ASSERT_NE(taken, nullptr);
  EXPECT_EQ(*taken, 3);
  EXPECT_FALSE(slot.write(4)) << "3 was taken";
}

TEST(LatestSlot, ATakenValueStaysWhileTheProducerGoesOn) {
  LatestSlot<int> slot;
  slot.write(10);
  const int* taken = slot.take();
  ASSERT_NE(taken, nullptr);
  for (int v = 11; v < 20; ++v) slot.write(v);  // cycles through the two other buffers
  EXPECT_EQ(*taken, 10);
  const int* next = slot.take();
  ASSERT_NE(next, nullptr);
  EXPECT_EQ(*next, 19);
}

TEST(LatestSlot, InPlaceWriteThenCommit) {
  LatestSlot<Stamped> slot;
  slot.write_buffer() = stamped(5, 1);
  EXPECT_FALSE(slot.commit());
  const Stamped* taken = slot.take();
  ASSERT_NE(taken, nullptr);
  EXPECT_EQ(taken->sequence, 5u);
  EXPECT_TRUE(whole(*taken, 1));
}

// Two threads: the consumer sees only whole values, each newer than the one
// before, and every value is either taken or reported overwritten.
TEST(LatestSlot, TwoThreadsSeeWholeValuesInIncreasingOrder) {
  const std::uint32_t seed = std::random_device{}();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::printf("LatestSlot two threads: seed %u\n", seed);
  std::mt19937_64 random(seed);
  const std::uint64_t key = random();
  constexpr std::uint64_t kValues = 200'000;
  // The producer pauses (yields) after a random share of its commits, so
  // that both "consumer behind" and "consumer waiting" happen.
  std::bernoulli_distribution pause(0.01 + 0.2 * std::uniform_real_distribution<double>(0.0, 1.0)(random));

  LatestSlot<Stamped> slot;
  std::uint64_t overwritten = 0;
  std::thread producer([&] {
    std::mt19937_64 producer_random(random());
    for (std::uint64_t sequence = 1; sequence <= kValues; ++sequence) {
      slot.write_buffer() = stamped(sequence, key);
      if (slot.commit()) ++overwritten;
      if (pause(producer_random)) std::this_thread::yield();
    }
  });

  std::uint64_t taken = 0, torn = 0, out_of_order = 0, last = 0;
  while (last < kValues) {
    const Stamped* value = slot.take();
    if (value == nullptr) {
      std::this_thread::yield();
      continue;
    }
    ++taken;
    if (!whole(*value, key)) ++torn;
    if (value->sequence <= last) ++out_of_order;
    last = value->sequence;
  }
  producer.join();

  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(last, kValues) << "the newest value is the last one taken";
  EXPECT_EQ(taken + overwritten, kValues) << "each value is taken or reported overwritten, never both";
  EXPECT_EQ(slot.take(), nullptr);
  std::printf("LatestSlot two threads: %llu taken, %llu overwritten\n", static_cast<unsigned long long>(taken),
              static_cast<unsigned long long>(overwritten));
}

}  // namespace
}  // namespace lapsurgie
