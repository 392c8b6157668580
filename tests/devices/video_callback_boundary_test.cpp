// GStreamer callbacks are exception boundaries: an owner's on_frame or
// on_event that throws on a streaming or supervisor thread is caught there,
// reported through the devices' internal error handler, and the source goes
// on (the failed pipeline is rebuilt) instead of std::terminate.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "lapsurgie/devices/internal_error.hpp"
#include "lapsurgie/devices/video/stereo_source.hpp"
#include "video_recorder.hpp"

namespace lapsurgie::devices::video {
namespace {

TEST(VideoCallbackBoundary, ThrowingCallbacksAreReportedAndFramesKeepComing) {
  std::mutex mutex;
  std::vector<std::string> reported;
  set_internal_error_handler([&](const std::string& what) {
    const std::lock_guard lock(mutex);
    reported.push_back(what);
  });
  lapsurgie::video::VideoSourceConfig config;
  config.kind = lapsurgie::video::SourceKind::test_pattern;
  config.eye_width = 320;
  config.eye_height = 240;
  config.fps = 30.0;
  config.restart_interval = 0.05;
  const auto made = make_stereo_source(config);
  ASSERT_TRUE(made) << made.error().message;
  StereoSource& source = *made.value();
  SourceRecorder recorder;
  SourceCallbacks callbacks = recorder.callbacks();
  std::atomic<int> frames{0};
  std::atomic<int> events{0};
  auto on_frame = callbacks.on_frame;
  auto on_event = callbacks.on_event;
  callbacks.on_frame = [&, on_frame](const StereoFrame& frame) {
    if (frames.fetch_add(1) == 0) throw std::runtime_error("on_frame exploded");
    on_frame(frame);
  };
  callbacks.on_event = [&, on_event](const SourceEvent& event) {
    if (events.fetch_add(1) == 0) throw std::runtime_error("on_event exploded");
    on_event(event);
  };
  ASSERT_TRUE(source.start(callbacks));
  EXPECT_TRUE(recorder.wait([&] { return recorder.frame_count >= 3; }));
  source.stop();
  set_internal_error_handler({});
  const std::lock_guard lock(mutex);
  ASSERT_GE(reported.size(), 2u);
  const auto has = [&](const std::string& part) {
    for (const std::string& r : reported) {
      if (r.find(part) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("video appsink callback")) << reported[0];
  EXPECT_TRUE(has("on_frame exploded"));
  EXPECT_TRUE(has("video source event callback"));
  EXPECT_TRUE(has("on_event exploded"));
}

}  // namespace
}  // namespace lapsurgie::devices::video
