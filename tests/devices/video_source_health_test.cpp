// The source's health model with hand-made times: a stream's first frame
// gets a key frame's grace, a running stream stalls after stall_timeout.
#include <gtest/gtest.h>

#include <vector>

#include "video/source_health.hpp"

namespace {

using lapsurgie::devices::video::SourceEvent;
using lapsurgie::devices::video::SourceEventKind;
using lapsurgie::devices::video::detail::SourceHealth;
using lapsurgie::devices::video::detail::StreamFormat;

constexpr std::int64_t kMs = 1'000'000;

struct Recorded {
  SourceHealth health{250 * kMs};
  std::vector<SourceEvent> events;
  Recorded() {
    health.enable([this](const SourceEvent& event) { events.push_back(event); });
  }
};

TEST(VideoSourceHealth, WaitingForTheFirstKeyFrameIsNotAStall) {
  Recorded r;
  r.health.on_started(0, "playing");
  r.health.check_stall(1000 * kMs);  // an IDR a second: no frame yet is normal
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].kind, SourceEventKind::started);
  r.health.check_stall(SourceHealth::kFirstFrameTimeoutNs + 1);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[1].kind, SourceEventKind::stalled);
  EXPECT_NE(r.events[1].message.find("no first frame after"), std::string::npos) << r.events[1].message;
}

TEST(VideoSourceHealth, ARunningStreamStallsAfterTheTimeoutAndRecovers) {
  Recorded r;
  const StreamFormat format{2560, 720, GST_VIDEO_FORMAT_I420};
  r.health.on_started(0, "playing");
  r.health.on_frame(500 * kMs, format);
  r.health.check_stall(700 * kMs);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[1].kind, SourceEventKind::streaming);
  r.health.check_stall(751 * kMs);
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[2].kind, SourceEventKind::stalled);
  EXPECT_NE(r.events[2].message.find("no frame for 251 ms"), std::string::npos) << r.events[2].message;
  r.health.check_stall(900 * kMs);  // reported once
  EXPECT_EQ(r.events.size(), 3u);
  r.health.on_frame(1000 * kMs, format);
  ASSERT_EQ(r.events.size(), 4u);
  EXPECT_EQ(r.events[3].kind, SourceEventKind::streaming);
}

TEST(VideoSourceHealth, FramesOlderThanTheTimeoutAreRejectedAndTheStreamStalls) {
  Recorded r;
  const StreamFormat format{2560, 720, GST_VIDEO_FORMAT_I420};
  r.health.on_started(0, "playing");
  r.health.on_frame(100 * kMs, format);
  EXPECT_FALSE(r.health.reject_stale(250 * kMs));  // at the timeout: still live
  // A backlog delivered after a network stall: every frame is too old.
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(r.health.reject_stale((400 + i) * kMs));
  r.health.check_stall(351 * kMs);
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[2].kind, SourceEventKind::stalled);
  EXPECT_NE(r.events[2].message.find("5 frames came too old to show as live, the last 404 ms old"), std::string::npos)
      << r.events[2].message;
  lapsurgie::devices::video::SourceCounters counters;
  r.health.fill(counters);
  EXPECT_EQ(counters.stale_frames, 5u);
  EXPECT_EQ(counters.frames, 1u);
}

}  // namespace
