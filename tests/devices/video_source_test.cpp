// Stereo sources without a network: every kind's pipeline is built, a bad
// description is refused naming its fault, absent cameras are reported lost
// and retried, the test pattern delivers stamped frames of the configured
// size, and a side-by-side image is split into the right halves, in place.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "lapsurgie/devices/video/stereo_source.hpp"
#include "video_recorder.hpp"

namespace lapsurgie::devices::video {
namespace {

using lapsurgie::video::SourceKind;
using lapsurgie::video::VideoSourceConfig;
using namespace std::chrono_literals;

VideoSourceConfig config_of(SourceKind kind) {
  VideoSourceConfig config;
  config.kind = kind;
  return config;
}

using Recorder = SourceRecorder;

TEST(VideoPipeline, DescribesAndBuildsEveryKind) {
  const std::vector<std::pair<SourceKind, std::vector<std::string>>> expected = {
      {SourceKind::test_pattern, {"videotestsrc name=left_src is-live=true", "width=1280,height=720",
                                  "appsink name=left sync=false max-buffers=1 drop=true", "appsink name=right"}},
      {SourceKind::v4l2_pair, {"v4l2src name=left_src device=/dev/video0", "v4l2src name=right_src device=/dev/video2",
                               "appsink name=left", "appsink name=right"}},
      {SourceKind::v4l2_side_by_side, {"v4l2src name=src device=/dev/video0", "width=2560,height=720",
                                       "appsink name=sink"}},
      {SourceKind::rtp_h264, {"udpsrc name=udp address=127.0.0.1 port=5600", "encoding-name=H264", "rtph264depay",
                              "h264parse", "avdec_h264", "appsink name=sink sync=false max-buffers=1 drop=true"}},
      {SourceKind::simulator, {"udpsrc name=udp", "port=5600", "rtph264depay", "avdec_h264", "appsink name=sink"}},
  };
  for (const auto& [kind, parts] : expected) {
    SCOPED_TRACE(std::string(lapsurgie::video::to_string(kind)));
    const VideoSourceConfig config = config_of(kind);
    const std::string description = pipeline_description(config);
    for (const std::string& part : parts) EXPECT_NE(description.find(part), std::string::npos) << description;
    EXPECT_EQ(description.find("jitterbuffer"), std::string::npos) << "no jitterbuffer by default";
    EXPECT_EQ(description.find("BGRx"), std::string::npos);
    const auto source = make_stereo_source(config);
    ASSERT_TRUE(source) << source.error().message;
    EXPECT_EQ(source.value()->description(), description);

    const SourceOptions bgrx{PixelFormat::bgrx};
    const std::string converted = pipeline_description(config, bgrx);
    EXPECT_NE(converted.find("videoconvert name="), std::string::npos) << converted;
    EXPECT_NE(converted.find("n-threads=2 ! video/x-raw,format=BGRx"), std::string::npos) << converted;
    const auto converted_source = make_stereo_source(config, bgrx);
    EXPECT_TRUE(converted_source) << converted_source.error().message;
  }
  VideoSourceConfig custom = config_of(SourceKind::rtp_h264);
  custom.pipeline = "videotestsrc ! appsink name=sink";
  EXPECT_EQ(pipeline_description(custom), custom.pipeline);
}

TEST(VideoPipeline, BadCustomPipelineIsRefusedNamingItsFault) {
  VideoSourceConfig config = config_of(SourceKind::rtp_h264);
  config.pipeline = "videotestsrc ! no_such_element_lapsurgie ! appsink name=sink";
  const auto missing = make_stereo_source(config);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no_such_element_lapsurgie"), std::string::npos) << missing.error().message;

  config.pipeline = "videotestsrc ! fakesink";
  const auto no_sink = make_stereo_source(config);
  ASSERT_FALSE(no_sink);
  EXPECT_NE(no_sink.error().message.find("appsink"), std::string::npos) << no_sink.error().message;
  EXPECT_NE(no_sink.error().message.find("videotestsrc ! fakesink"), std::string::npos);

  config.pipeline = "videotestsrc ! video/x-raw,width=notanumber ! appsink name=sink";
  const auto bad_caps = make_stereo_source(config);
  ASSERT_FALSE(bad_caps);
  EXPECT_NE(bad_caps.error().message.find("width=notanumber"), std::string::npos) << bad_caps.error().message;
}

void expect_lost_and_retried(VideoSourceConfig config) {
  config.restart_interval = 0.1;
  const auto made = make_stereo_source(config);
  ASSERT_TRUE(made) << made.error().message;
  StereoSource& source = *made.value();
  Recorder recorder;
  const auto started = source.start(recorder.callbacks());
  ASSERT_TRUE(started) << started.error().message;
  EXPECT_TRUE(recorder.wait([&] { return recorder.count(SourceEventKind::lost) > 0; }));
  // Retried every restart_interval, and one loss is one event, not one per attempt.
  EXPECT_TRUE(recorder.wait([&] { return source.counters().restarts >= 3; }));
  source.stop();
  const std::lock_guard lock(recorder.mutex);
  ASSERT_EQ(recorder.count(SourceEventKind::lost), 1U);
  for (const SourceEvent& event : recorder.events) {
    if (event.kind != SourceEventKind::lost) continue;
    std::printf("lost: %s\n", event.message.c_str());
    EXPECT_NE(event.message.find("/dev/lapsurgie-no-camera"), std::string::npos) << event.message;
    EXPECT_GT(event.steady_ns, 0);
  }
  EXPECT_EQ(recorder.frame_count, 0U);
  EXPECT_EQ(source.counters().losses, 1U);
}

TEST(VideoSource, AbsentCameraPairIsLostAndRetried) {
  VideoSourceConfig config = config_of(SourceKind::v4l2_pair);
  config.left_device = "/dev/lapsurgie-no-camera-left";
  config.right_device = "/dev/lapsurgie-no-camera-right";
  expect_lost_and_retried(config);
}

TEST(VideoSource, AbsentSideBySideCameraIsLostAndRetried) {
  VideoSourceConfig config = config_of(SourceKind::v4l2_side_by_side);
  config.device = "/dev/lapsurgie-no-camera";
  expect_lost_and_retried(config);
}

void expect_stamped_test_pattern(PixelFormat output) {
  VideoSourceConfig config = config_of(SourceKind::test_pattern);
  config.eye_width = 320;
  config.eye_height = 240;
  config.fps = 30.0;
  const auto made = make_stereo_source(config, SourceOptions{output});
  ASSERT_TRUE(made) << made.error().message;
  Recorder recorder;
  recorder.keep = 8;
  ASSERT_TRUE(made.value()->start(recorder.callbacks()));
  EXPECT_TRUE(recorder.wait([&] { return recorder.frames.size() >= recorder.keep; }));
  made.value()->stop();
  std::uint64_t frames_at_stop = 0;
  std::size_t events_at_stop = 0;
  {
    const std::lock_guard lock(recorder.mutex);
    frames_at_stop = recorder.frame_count;
    events_at_stop = recorder.events.size();
  }
  std::this_thread::sleep_for(100ms);  // three frame periods: nothing may come after stop()
  const std::lock_guard lock(recorder.mutex);
  EXPECT_EQ(recorder.frame_count, frames_at_stop);
  EXPECT_EQ(recorder.events.size(), events_at_stop);
  ASSERT_GE(recorder.frames.size(), recorder.keep);
  ASSERT_GE(recorder.events.size(), 2U);
  EXPECT_EQ(recorder.events[0].kind, SourceEventKind::started);
  EXPECT_EQ(recorder.events[1].kind, SourceEventKind::streaming);
  for (std::size_t i = 0; i < recorder.frames.size(); ++i) {
    const StereoFrame& frame = recorder.frames[i];
    EXPECT_EQ(frame.format, output);
    EXPECT_EQ(frame.eye_width(), 320);
    EXPECT_EQ(frame.eye_height(), 240);
    EXPECT_EQ(frame.sequence, i);
    EXPECT_NE(frame.storage, nullptr);
    EXPECT_EQ(frame.first_packet_steady_ns, 0) << "not RTP";
    ASSERT_TRUE(frame.stamp.has_value()) << "frame " << i;
    if (i > 0 && recorder.frames[i - 1].stamp) {
      EXPECT_GT(frame.stamp->frame_index, recorder.frames[i - 1].stamp->frame_index);
      EXPECT_GT(frame.stamp->capture_ns, recorder.frames[i - 1].stamp->capture_ns);
    }
    if (output == PixelFormat::i420) {
      EXPECT_EQ(frame.right_i420.width, 320);
      EXPECT_NE(frame.left_i420.y, frame.right_i420.y);
    } else {
      EXPECT_GE(frame.left_packed.stride, 4 * 320);
      EXPECT_NE(frame.left_packed.data, frame.right_packed.data);
    }
  }
}

TEST(VideoSource, TestPatternDeliversStampedI420FramesOfConfiguredSize) {
  expect_stamped_test_pattern(PixelFormat::i420);
}

TEST(VideoSource, TestPatternDeliversStampedBgrxFramesOfConfiguredSize) {
  expect_stamped_test_pattern(PixelFormat::bgrx);
}

// Every pixel of the plane view equals `value`.
bool uniform(const std::uint8_t* plane, int stride, int width, int height, std::uint8_t value) {
  for (int row = 0; row < height; ++row) {
    for (int x = 0; x < width; ++x) {
      if (plane[row * stride + x] != value) return false;
    }
  }
  return true;
}

TEST(VideoSource, SideBySideImageIsSplitIntoItsHalvesWithoutCopy) {
  // Left half red, right half blue: the compositor places two solid sources.
  VideoSourceConfig config = config_of(SourceKind::v4l2_side_by_side);
  config.pipeline =
      "compositor name=mix sink_1::xpos=160 ! video/x-raw,format=I420,width=320,height=96 ! appsink name=sink  "
      "videotestsrc is-live=true pattern=red ! video/x-raw,format=I420,width=160,height=96,framerate=30/1 ! mix.  "
      "videotestsrc is-live=true pattern=blue ! video/x-raw,format=I420,width=160,height=96,framerate=30/1 ! mix.";
  {
    const PixelFormat output = PixelFormat::i420;
    const auto made = make_stereo_source(config, SourceOptions{output});
    ASSERT_TRUE(made) << made.error().message;
    Recorder recorder;
    recorder.keep = 3;
    ASSERT_TRUE(made.value()->start(recorder.callbacks()));
    EXPECT_TRUE(recorder.wait([&] { return recorder.frames.size() >= recorder.keep; }));
    made.value()->stop();
    const std::lock_guard lock(recorder.mutex);
    ASSERT_FALSE(recorder.frames.empty());
    const StereoFrame& frame = recorder.frames.back();
    const auto& left = frame.left_i420;
    const auto& right = frame.right_i420;
    ASSERT_EQ(left.width, 160);
    ASSERT_EQ(right.width, 160);
    ASSERT_EQ(left.height, 96);
    // Views into one image: the right eye starts half a row further on.
    EXPECT_EQ(right.y, left.y + 160);
    EXPECT_EQ(right.u, left.u + 80);
    EXPECT_EQ(right.v, left.v + 80);
    EXPECT_EQ(right.y_stride, left.y_stride);
    // BT.601 red is Y 81 U 90 V 240, blue Y 41 U 240 V 110 (videotestsrc's colours).
    const std::uint8_t left_y = left.y[0];
    const std::uint8_t right_y = right.y[0];
    EXPECT_NE(left_y, right_y);
    EXPECT_LT(left.u[0], 128);
    EXPECT_GT(left.v[0], 128);
    EXPECT_GT(right.u[0], 128);
    EXPECT_TRUE(uniform(left.y, left.y_stride, 160, 96, left_y));
    EXPECT_TRUE(uniform(right.y, right.y_stride, 160, 96, right_y));
    EXPECT_TRUE(uniform(left.u, left.u_stride, 80, 48, left.u[0]));
    EXPECT_TRUE(uniform(right.u, right.u_stride, 80, 48, right.u[0]));
    EXPECT_TRUE(uniform(left.v, left.v_stride, 80, 48, left.v[0]));
    EXPECT_TRUE(uniform(right.v, right.v_stride, 80, 48, right.v[0]));
    EXPECT_FALSE(frame.stamp.has_value()) << "a solid image carries no stamp";
  }
}

TEST(VideoSource, SideBySideBgrxImageIsSplitIntoItsHalvesWithoutCopy) {
  VideoSourceConfig config = config_of(SourceKind::v4l2_side_by_side);
  config.pipeline =
      "compositor name=mix sink_1::xpos=160 ! video/x-raw,width=320,height=96 ! videoconvert name=convert ! "
      "video/x-raw,format=BGRx ! appsink name=sink  "
      "videotestsrc is-live=true pattern=red ! video/x-raw,width=160,height=96,framerate=30/1 ! mix.  "
      "videotestsrc is-live=true pattern=blue ! video/x-raw,width=160,height=96,framerate=30/1 ! mix.";
  const auto made = make_stereo_source(config, SourceOptions{PixelFormat::bgrx});
  ASSERT_TRUE(made) << made.error().message;
  Recorder recorder;
  recorder.keep = 2;
  ASSERT_TRUE(made.value()->start(recorder.callbacks()));
  EXPECT_TRUE(recorder.wait([&] { return recorder.frames.size() >= recorder.keep; }));
  made.value()->stop();
  const std::lock_guard lock(recorder.mutex);
  ASSERT_FALSE(recorder.frames.empty());
  const StereoFrame& frame = recorder.frames.back();
  ASSERT_EQ(frame.format, PixelFormat::bgrx);
  const PackedView& left = frame.left_packed;
  const PackedView& right = frame.right_packed;
  ASSERT_EQ(left.width, 160);
  ASSERT_EQ(right.width, 160);
  ASSERT_EQ(left.height, 96);
  EXPECT_EQ(right.data, left.data + 4 * 160);
  for (int row = 0; row < 96; ++row) {
    for (int x = 0; x < 160; ++x) {
      const std::uint8_t* l = left.data + row * left.stride + 4 * x;
      const std::uint8_t* r = right.data + row * right.stride + 4 * x;
      ASSERT_TRUE(l[2] > 200 && l[0] < 60) << "left not red at " << x << "," << row;   // B G R x
      ASSERT_TRUE(r[0] > 200 && r[2] < 60) << "right not blue at " << x << "," << row;
    }
  }
}

TEST(VideoSource, AnEndedPipelineIsLostRestartedAndRecovers) {
  // Ends after 5 frames every time it runs: lost, rebuilt, streaming again.
  VideoSourceConfig config = config_of(SourceKind::v4l2_side_by_side);
  config.restart_interval = 0.05;
  config.pipeline =
      "videotestsrc is-live=true num-buffers=5 ! video/x-raw,format=I420,width=128,height=32,framerate=50/1 ! "
      "appsink name=sink";
  const auto made = make_stereo_source(config);
  ASSERT_TRUE(made) << made.error().message;
  Recorder recorder;
  recorder.keep = 0;
  ASSERT_TRUE(made.value()->start(recorder.callbacks()));
  EXPECT_TRUE(recorder.wait([&] { return recorder.count(SourceEventKind::streaming) >= 2; }));
  made.value()->stop();
  const std::lock_guard lock(recorder.mutex);
  std::vector<SourceEventKind> kinds;
  for (const SourceEvent& event : recorder.events) kinds.push_back(event.kind);
  ASSERT_GE(kinds.size(), 5U);
  EXPECT_EQ(kinds[0], SourceEventKind::started);
  EXPECT_EQ(kinds[1], SourceEventKind::streaming);
  EXPECT_EQ(kinds[2], SourceEventKind::lost);
  EXPECT_NE(recorder.events[2].message.find("end of stream"), std::string::npos) << recorder.events[2].message;
  EXPECT_EQ(kinds[3], SourceEventKind::started);
  EXPECT_EQ(kinds[4], SourceEventKind::streaming);
  EXPECT_NE(recorder.events[4].message.find("recovered"), std::string::npos) << recorder.events[4].message;
  EXPECT_GE(made.value()->counters().restarts, 1U);
  EXPECT_GE(made.value()->counters().losses, 1U);
  EXPECT_GE(recorder.frame_count, 6U);
}

}  // namespace
}  // namespace lapsurgie::devices::video
