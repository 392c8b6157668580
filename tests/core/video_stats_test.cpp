#include <gtest/gtest.h>

#include <cstdint>
#include <optional>

#include "lapsurgie/video/video_stats.hpp"

namespace lapsurgie::video {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kSteady0 = 1'000'000 * kMs;                  // an arbitrary monotonic origin
constexpr std::int64_t kRealtime0 = 1'767'225'600'000LL * kMs;       // 2026-01-01, CLOCK_REALTIME
constexpr std::int64_t kFrame60 = 16'666'667;                        // ns, one frame at 60 fps
constexpr double kBin = FrameLatencyHistogram::kBinWidth;

// A sender and a screen on one clock pair: frame k is captured at t_k and
// shown `latency` later; steady and realtime advance together.
struct StampedRun {
  VideoStats stats{0.1};
  std::int64_t period_ns = kFrame60;

  std::int64_t captured(std::uint32_t k) const { return static_cast<std::int64_t>(k) * period_ns; }
  void receive(std::uint32_t k, std::int64_t latency_ns = 0) {
    stats.on_received(FrameStamp{kRealtime0 + captured(k), k}, kSteady0 + captured(k) + latency_ns / 2);
  }
  void present(std::uint32_t k, std::int64_t latency_ns, std::int64_t first_packet_before_ns = 0) {
    const std::int64_t shown = captured(k) + latency_ns;
    stats.on_presented(FrameStamp{kRealtime0 + captured(k), k},
                       first_packet_before_ns > 0 ? kSteady0 + shown - first_packet_before_ns : 0,
                       kSteady0 + shown, kRealtime0 + shown);
  }
  void frame(std::uint32_t k, std::int64_t latency_ns, std::int64_t first_packet_before_ns = 0) {
    receive(k, latency_ns);
    present(k, latency_ns, first_packet_before_ns);
  }
  [[nodiscard]] VideoSummary at(std::int64_t since_origin_ns) const {
    return stats.summary(kSteady0 + since_origin_ns);
  }
};

TEST(VideoStats, NothingYetIsNotFrozenAndHasNoAge) {
  const VideoStats stats;
  const VideoSummary s = stats.summary(kSteady0);
  EXPECT_EQ(s.received, 0u);
  EXPECT_EQ(s.presented, 0u);
  EXPECT_EQ(s.fps, 0.0);
  EXPECT_EQ(s.last_presented_age, -1.0);
  EXPECT_FALSE(s.frozen);
  EXPECT_EQ(s.glass_to_glass.count, 0u);
  EXPECT_DOUBLE_EQ(stats.freeze_after(), 0.1);
}

TEST(VideoStats, CountsReceivedPresentedAndGapsInFrameNumbers) {
  StampedRun run;
  for (std::uint32_t k : {0U, 1U, 2U, 5U, 6U, 10U}) run.frame(k, 40 * kMs);
  const VideoSummary s = run.at(run.captured(10) + 40 * kMs);
  EXPECT_EQ(s.received, 6u);
  EXPECT_EQ(s.presented, 6u);
  EXPECT_EQ(s.dropped_gaps, 5u);  // 3, 4 and 7, 8, 9
  EXPECT_EQ(s.dropped_replaced, 0u);
  EXPECT_EQ(s.dropped, 5u);
}

TEST(VideoStats, FramesReplacedBeforePresentationAreDropped) {
  StampedRun run;
  run.frame(0, 30 * kMs);
  run.receive(1);
  run.receive(2);  // 1 never shown
  run.present(2, 30 * kMs);
  run.receive(3);
  run.receive(4);
  run.receive(5);  // 3, 4 never shown
  run.present(5, 30 * kMs);
  const VideoSummary s = run.at(run.captured(5) + 30 * kMs);
  EXPECT_EQ(s.received, 6u);
  EXPECT_EQ(s.presented, 3u);
  EXPECT_EQ(s.dropped_replaced, 3u);
  EXPECT_EQ(s.dropped_gaps, 0u);
  EXPECT_EQ(s.dropped, 3u);
}

TEST(VideoStats, SenderRestartAndCounterWrapCountNoFalseGaps) {
  VideoStats stats;
  auto receive = [&stats](std::uint32_t k) { stats.on_received(FrameStamp{kRealtime0, k}, kSteady0); };
  receive(100);
  receive(101);
  receive(0);  // the sender restarted
  receive(1);
  receive(0xFFFFFFFEU);  // a big jump back is a restart too (modulo 2^32: a step of −3)
  receive(0xFFFFFFFFU);
  receive(0);  // wrap: the next frame
  receive(3);  // 1, 2 missing
  EXPECT_EQ(stats.summary(kSteady0).dropped_gaps, 2u);
}

TEST(VideoStats, GlassToGlassPercentilesOverTheWholeRun) {
  StampedRun run;
  // Frame k is shown (k + 1) ms after capture: latencies 1 … 100 ms.
  for (std::uint32_t k = 0; k < 100; ++k) run.frame(k, (k + 1) * kMs);
  const VideoSummary s = run.at(run.captured(99) + 100 * kMs);
  EXPECT_EQ(s.glass_to_glass.count, 100u);
  EXPECT_NEAR(s.glass_to_glass.p50, 0.050, kBin + 1e-9);
  EXPECT_NEAR(s.glass_to_glass.p99, 0.099, kBin + 1e-9);
  EXPECT_NEAR(s.glass_to_glass.max, 0.100, 1e-9);
  EXPECT_EQ(s.console_added.count, 0u);  // no RTP arrival times given
  EXPECT_EQ(s.unstamped, 0u);
}

TEST(VideoStats, LatenciesBeyondTwentyMillisecondsAreResolved) {
  StampedRun run;
  for (std::uint32_t k = 0; k < 50; ++k) run.frame(k, 180 * kMs);
  for (std::uint32_t k = 50; k < 100; ++k) run.frame(k, 35 * kMs);
  const VideoSummary s = run.at(run.captured(99) + 35 * kMs);
  EXPECT_NEAR(s.glass_to_glass.p50, 0.035, kBin + 1e-9);
  EXPECT_NEAR(s.glass_to_glass.p99, 0.180, kBin + 1e-9);
  // Beyond the histogram's 2 s: reported as the largest value seen.
  run.frame(100, 2500 * kMs);
  for (std::uint32_t k = 101; k < 200; ++k) run.frame(k, 2600 * kMs);
  const VideoSummary late = run.at(run.captured(199) + 2600 * kMs);
  EXPECT_NEAR(late.glass_to_glass.p99, 2.6, 1e-9);
  EXPECT_NEAR(late.glass_to_glass.max, 2.6, 1e-9);
}

TEST(VideoStats, ConsoleAddedLatencyFromTheFirstRtpPacket) {
  StampedRun run;
  for (std::uint32_t k = 0; k < 10; ++k) run.frame(k, 60 * kMs, (k < 5 ? 4 : 12) * kMs);
  const VideoSummary s = run.at(run.captured(9) + 60 * kMs);
  EXPECT_EQ(s.console_added.count, 10u);
  EXPECT_NEAR(s.console_added.p50, 0.004, kBin + 1e-9);
  EXPECT_NEAR(s.console_added.p99, 0.012, kBin + 1e-9);
  EXPECT_NEAR(s.console_added.max, 0.012, 1e-9);
  EXPECT_NEAR(s.glass_to_glass.p50, 0.060, kBin + 1e-9);
}

TEST(VideoStats, RecentLatencyCoversTheLastTwoSeconds) {
  StampedRun run;
  run.period_ns = 100 * kMs;  // 10 fps
  for (std::uint32_t k = 0; k < 20; ++k) run.frame(k, 200 * kMs);   // first 2 s: 200 ms
  for (std::uint32_t k = 20; k < 40; ++k) run.frame(k, 50 * kMs);   // next 2 s: 50 ms
  // At 4.15 s the window (2.15, 4.15] holds only frames shown at 50 ms.
  const VideoSummary s = run.at(run.captured(39) + 250 * kMs);
  EXPECT_EQ(s.recent_glass_to_glass.count, 18u);
  EXPECT_NEAR(s.recent_glass_to_glass.p50, 0.050, 1e-9);
  EXPECT_NEAR(s.recent_glass_to_glass.p99, 0.050, 1e-9);
  EXPECT_NEAR(s.recent_glass_to_glass.max, 0.050, 1e-9);
  EXPECT_NEAR(s.glass_to_glass.p99, 0.200, kBin + 1e-9);  // the whole run still has them

  // Part-way through the change.
  StampedRun mixed;
  mixed.period_ns = 100 * kMs;
  for (std::uint32_t k = 0; k < 20; ++k) mixed.frame(k, 200 * kMs);
  for (std::uint32_t k = 20; k < 35; ++k) mixed.frame(k, 50 * kMs);
  const VideoSummary m = mixed.at(mixed.captured(34) + 50 * kMs);  // 3.45 s: window (1.45, 3.45]
  EXPECT_EQ(m.recent_glass_to_glass.count, 22u);  // 7 at 200 ms (shown 1.5 … 2.1 s) + 15 at 50 ms
  EXPECT_NEAR(m.recent_glass_to_glass.p50, 0.050, 1e-9);
  EXPECT_NEAR(m.recent_glass_to_glass.max, 0.200, 1e-9);
  // Nothing shown for 2 s: the window is empty.
  EXPECT_EQ(mixed.at(mixed.captured(34) + 50 * kMs + 2000 * kMs).recent_glass_to_glass.count, 0u);
}

TEST(VideoStats, FpsOverTheLastSecond) {
  StampedRun run;
  for (std::uint32_t k = 0; k < 180; ++k) run.frame(k, 30 * kMs);  // 3 s at 60 fps
  const std::int64_t last = run.captured(179) + 30 * kMs;
  EXPECT_NEAR(run.at(last).fps, 60.0, 1e-6);
  EXPECT_NEAR(run.at(last + 500 * kMs).fps, 30.0, 1.0);  // stopped half a second ago
  EXPECT_EQ(run.at(last + 1000 * kMs).fps, 0.0);

  StampedRun starting;
  for (std::uint32_t k = 0; k <= 30; ++k) starting.frame(k, 30 * kMs);  // the first half second
  EXPECT_NEAR(starting.at(starting.captured(30) + 30 * kMs).fps, 60.0, 0.01);

  StampedRun slow;
  slow.period_ns = 40 * kMs;  // 25 fps
  for (std::uint32_t k = 0; k < 100; ++k) slow.frame(k, 30 * kMs);
  EXPECT_NEAR(slow.at(slow.captured(99) + 30 * kMs).fps, 25.0, 1e-6);
}

TEST(VideoStats, FrozenWhenNoNewFrameWithinTheThreshold) {
  StampedRun run;  // freeze_after 0.1 s
  run.frame(0, 0);
  EXPECT_FALSE(run.at(50 * kMs).frozen);
  EXPECT_NEAR(run.at(50 * kMs).last_presented_age, 0.050, 1e-9);
  EXPECT_FALSE(run.at(100 * kMs).frozen);  // exactly the threshold: not yet
  EXPECT_TRUE(run.at(101 * kMs).frozen);
  EXPECT_NEAR(run.at(150 * kMs).last_presented_age, 0.150, 1e-9);
  run.period_ns = 160 * kMs;
  run.frame(1, 0);  // a new frame at 160 ms
  EXPECT_FALSE(run.at(160 * kMs).frozen);
  EXPECT_NEAR(run.at(170 * kMs).last_presented_age, 0.010, 1e-9);
}

TEST(VideoStats, TheSameFrameShownAgainIsFrozenAtOnce) {
  StampedRun run;
  run.frame(0, 20 * kMs);
  run.frame(1, 20 * kMs);
  // The stream goes on, but it carries frame 1 again (a stuck sender).
  const std::int64_t again = run.captured(2) + 20 * kMs;
  run.stats.on_received(FrameStamp{kRealtime0 + run.captured(1), 1}, kSteady0 + again);
  run.stats.on_presented(FrameStamp{kRealtime0 + run.captured(1), 1}, 0, kSteady0 + again, kRealtime0 + again);
  const VideoSummary s = run.at(again);
  EXPECT_TRUE(s.frozen);
  EXPECT_EQ(s.repeated, 1u);
  EXPECT_EQ(s.presented, 3u);
  EXPECT_EQ(s.glass_to_glass.count, 2u);  // the repeat is no latency sample
  EXPECT_NEAR(s.last_presented_age, static_cast<double>(again - run.captured(1) - 20 * kMs) * 1e-9, 1e-9);
  // A new frame clears it.
  run.frame(3, 20 * kMs);
  EXPECT_FALSE(run.at(run.captured(3) + 20 * kMs).frozen);
}

TEST(VideoStats, ARestartedSendersFirstFrameIsNewNotARepeat) {
  // The first sender got one frame out (frame 0) before it died; the new one
  // numbers from 0 again, captured later: a new image with a latency sample.
  StampedRun run;
  run.frame(0, 20 * kMs);
  const std::int64_t later = 3'000 * kMs;
  run.stats.on_received(FrameStamp{kRealtime0 + later, 0}, kSteady0 + later + 10 * kMs);
  run.stats.on_presented(FrameStamp{kRealtime0 + later, 0}, 0, kSteady0 + later + 20 * kMs,
                         kRealtime0 + later + 20 * kMs);
  const VideoSummary s = run.at(later + 20 * kMs);
  EXPECT_EQ(s.presented, 2u);
  EXPECT_EQ(s.repeated, 0u);
  EXPECT_EQ(s.glass_to_glass.count, 2u);
  EXPECT_FALSE(s.frozen);
}

TEST(VideoStats, UnstampedFramesAndClocksAheadAreCountedNotMeasured) {
  VideoStats stats;
  stats.on_received(std::nullopt, kSteady0);
  stats.on_presented(std::nullopt, 0, kSteady0 + 10 * kMs, kRealtime0 + 10 * kMs);
  stats.on_received(std::nullopt, kSteady0 + 20 * kMs);
  stats.on_presented(std::nullopt, 0, kSteady0 + 30 * kMs, kRealtime0 + 30 * kMs);
  // A stamp 5 ms in the future: the sender's clock is ahead of ours.
  stats.on_received(FrameStamp{kRealtime0 + 55 * kMs, 7}, kSteady0 + 40 * kMs);
  stats.on_presented(FrameStamp{kRealtime0 + 55 * kMs, 7}, 0, kSteady0 + 50 * kMs, kRealtime0 + 50 * kMs);
  const VideoSummary s = stats.summary(kSteady0 + 50 * kMs);
  EXPECT_EQ(s.presented, 3u);
  EXPECT_EQ(s.unstamped, 2u);
  EXPECT_EQ(s.stamps_from_future, 1u);
  EXPECT_EQ(s.glass_to_glass.count, 0u);
  EXPECT_EQ(s.recent_glass_to_glass.count, 0u);
  EXPECT_EQ(s.repeated, 0u);  // unstamped frames cannot be told apart: never a repeat
  EXPECT_FALSE(s.frozen);
}

TEST(VideoStats, NumberedFramesWithoutACaptureTimeGiveNoGlassToGlass) {
  // A replayed recording: frame numbers, capture_ns 0; the console-added
  // latency (first RTP packet → screen) is still measured.
  VideoStats stats{0.1};
  for (std::uint32_t k = 0; k < 5; ++k) {
    const std::int64_t shown = kSteady0 + k * kFrame60;
    stats.on_received(FrameStamp{0, k}, shown - 2 * kMs);
    stats.on_presented(FrameStamp{0, k}, shown - 4 * kMs, shown, kRealtime0 + k * kFrame60);
  }
  const VideoSummary s = stats.summary(kSteady0 + 5 * kFrame60);
  EXPECT_EQ(s.presented, 5u);
  EXPECT_EQ(s.unstamped, 0u);
  EXPECT_EQ(s.dropped, 0u);
  EXPECT_EQ(s.glass_to_glass.count, 0u);
  EXPECT_EQ(s.console_added.count, 5u);
  EXPECT_NEAR(s.console_added.p50, 0.004, kBin);
}

TEST(FrameLatencyHistogram, BinsOfATenthOfAMillisecondUpToTwoSeconds) {
  FrameLatencyHistogram histogram;
  EXPECT_EQ(histogram.quantile(0.5), 0.0);
  histogram.add(0.0312);
  EXPECT_NEAR(histogram.quantile(0.5), 0.0312, kBin);
  EXPECT_LE(histogram.quantile(0.5), 0.0312);  // never above the largest seen
  histogram.add(-1.0);  // counts as 0
  EXPECT_EQ(histogram.count(), 2u);
  EXPECT_NEAR(histogram.quantile(0.0), kBin, 1e-12);
  histogram.add(5.0);
  EXPECT_EQ(histogram.quantile(1.0), 5.0);
  EXPECT_EQ(histogram.max(), 5.0);
}

}  // namespace
}  // namespace lapsurgie::video
