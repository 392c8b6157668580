// The RTP/H.264 path end to end on loopback with the real encoder and
// decoder: stamps survive it exactly, the first-packet time is the frame's,
// a sender that goes away stalls the source and one that comes back resumes
// it, a new size is reported as a format change, and a file written by the
// sender replays frame for frame. Each test on its own UDP port (56000 + n).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include <unistd.h>

#include "lapsurgie/devices/video/h264_sender.hpp"
#include "lapsurgie/devices/video/stereo_source.hpp"
#include "video_recorder.hpp"

namespace lapsurgie::devices::video {
namespace {

using lapsurgie::video::FrameStamp;
using lapsurgie::video::SourceKind;
using lapsurgie::video::VideoSourceConfig;
using namespace std::chrono_literals;

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// A deterministic, odd capture time per frame: compared exactly after decoding.
std::int64_t capture_ns_of(std::uint32_t index) {
  return lapsurgie::devices::video::test_capture_base_ns() + static_cast<std::int64_t>(index) * 16'666'667LL + index % 7;
}

// Long streams: count the frames, keep none (the decoder's buffers stay free).
struct Recorder : SourceRecorder {
  Recorder() { keep = 0; }
};

// A side-by-side I420 image with moving content (so the encoder has work)
// and the stamp strip in the left eye.
class StampedImage {
 public:
  StampedImage(int width, int height)
      : width_(width), height_(height), y_(static_cast<std::size_t>(width * height)),
        u_(static_cast<std::size_t>(width * height / 4), 128), v_(u_.size(), 128) {}

  lapsurgie::video::ConstI420View frame(std::uint32_t index) {
    for (int row = 0; row < height_; ++row) {
      for (int x = 0; x < width_; ++x) {
        y_[static_cast<std::size_t>(row * width_ + x)] = static_cast<std::uint8_t>(40 + (x + row + 3 * index) % 160);
      }
    }
    const lapsurgie::video::I420View image{width_, height_, y_.data(), width_, u_.data(), width_ / 2,
                                           v_.data(), width_ / 2};
    lapsurgie::video::I420View left = image;
    left.width = width_ / 2;
    EXPECT_TRUE(lapsurgie::video::write_timestamp_strip(left, FrameStamp{capture_ns_of(index), index}));
    return image;
  }

 private:
  int width_, height_;
  std::vector<std::uint8_t> y_, u_, v_;
};

struct Sent {
  std::map<std::uint32_t, std::int64_t> pushed_steady_ns;  ///< accepted frames only
  SenderCounters counters;
};

// Pushes frames first_index, first_index + 1, … at `fps` for `count` frames.
Sent send_frames(H264Sender& sender, int width, int height, double fps, std::uint32_t first_index, int count) {
  Sent sent;
  StampedImage image(width, height);
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / fps));
  auto next = std::chrono::steady_clock::now();
  for (int n = 0; n < count; ++n) {
    const std::uint32_t index = first_index + static_cast<std::uint32_t>(n);
    const auto view = image.frame(index);
    const std::int64_t push_ns = steady_now_ns();
    if (sender.push(view, capture_ns_of(index))) sent.pushed_steady_ns[index] = push_ns;
    next += period;
    std::this_thread::sleep_until(next);  // the camera's frame clock
  }
  sent.counters = sender.counters();
  return sent;
}

std::unique_ptr<H264Sender> make_sender(int port, int width, int height) {
  H264SenderOptions options;
  options.port = port;
  options.width = width;
  options.height = height;
  options.fps = 30.0;
  options.bitrate_kbps = 4000;
  auto sender = H264Sender::create(options);
  EXPECT_TRUE(sender) << sender.error().message;
  return sender ? std::move(sender).value() : nullptr;
}

std::unique_ptr<StereoSource> start_receiver(int port, Recorder& recorder, double stall_timeout = 0.25) {
  VideoSourceConfig config;
  config.kind = SourceKind::rtp_h264;
  config.address = "127.0.0.1";
  config.port = port;
  config.stall_timeout = stall_timeout;
  auto made = make_stereo_source(config);
  EXPECT_TRUE(made) << made.error().message;
  if (!made) return nullptr;
  auto started = made.value()->start(recorder.callbacks());
  EXPECT_TRUE(started) << started.error().message;
  EXPECT_TRUE(recorder.wait([&] { return recorder.count(SourceEventKind::started) > 0; }));
  return std::move(made).value();
}

TEST(VideoRtp, StampsSurviveRealH264At720pPerEyeExactly) {
  constexpr int port = 56001;
  Recorder recorder;
  const auto source = start_receiver(port, recorder);
  ASSERT_TRUE(source);
  const auto sender = make_sender(port, 2560, 720);
  ASSERT_TRUE(sender);
  const Sent sent = send_frames(*sender, 2560, 720, 30.0, 0, 45);
  sender->finish();
  ASSERT_FALSE(sent.pushed_steady_ns.empty());
  const std::uint32_t last_sent = sent.pushed_steady_ns.rbegin()->first;
  EXPECT_TRUE(recorder.wait([&] { return recorder.last_index() == last_sent; }));
  source->stop();

  const std::lock_guard lock(recorder.mutex);
  std::printf("sent %zu frames (%llu dropped at the encoder), received %zu stamped of %llu, %llu RTP packets\n",
              sent.pushed_steady_ns.size(), static_cast<unsigned long long>(sent.counters.frames_dropped),
              recorder.stamped.size(), static_cast<unsigned long long>(recorder.frame_count),
              static_cast<unsigned long long>(source->counters().rtp_packets));
  ASSERT_FALSE(recorder.stamped.empty());
  // Every frame sent is received (loopback), in order, with its exact stamp.
  EXPECT_EQ(recorder.stamped.size(), sent.pushed_steady_ns.size());
  std::vector<double> push_to_first_packet_ms;
  std::vector<double> first_packet_to_delivery_ms;
  for (std::size_t i = 0; i < recorder.stamped.size(); ++i) {
    const ReceivedStamp& frame = recorder.stamped[i];
    SCOPED_TRACE("frame index " + std::to_string(frame.stamp.frame_index));
    ASSERT_TRUE(sent.pushed_steady_ns.count(frame.stamp.frame_index)) << "a frame that was never sent";
    EXPECT_EQ(frame.stamp.capture_ns, capture_ns_of(frame.stamp.frame_index));
    if (i > 0) EXPECT_GT(frame.stamp.frame_index, recorder.stamped[i - 1].stamp.frame_index);
    EXPECT_EQ(frame.eye_width, 1280);
    EXPECT_EQ(frame.eye_height, 720);
    // The first packet of this frame: after its push, before its delivery,
    // and later than the previous frame's first packet.
    const std::int64_t pushed_ns = sent.pushed_steady_ns.at(frame.stamp.frame_index);
    ASSERT_GT(frame.first_packet_steady_ns, 0);
    EXPECT_GE(frame.first_packet_steady_ns, pushed_ns);
    EXPECT_LE(frame.first_packet_steady_ns, frame.delivered_steady_ns);
    if (i > 0) EXPECT_GT(frame.first_packet_steady_ns, recorder.stamped[i - 1].first_packet_steady_ns);
    push_to_first_packet_ms.push_back(static_cast<double>(frame.first_packet_steady_ns - pushed_ns) / 1e6);
    first_packet_to_delivery_ms.push_back(
        static_cast<double>(frame.delivered_steady_ns - frame.first_packet_steady_ns) / 1e6);
  }
  auto median = [](std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values.empty() ? 0.0 : values[values.size() / 2];
  };
  std::printf("median push → first packet %.1f ms (encode), first packet → delivered %.1f ms (decode)\n",
              median(push_to_first_packet_ms), median(first_packet_to_delivery_ms));
}

TEST(VideoRtp, LostSenderStallsAndANewSenderResumesTheStream) {
  constexpr int port = 56002;
  Recorder recorder;
  const auto source = start_receiver(port, recorder);
  ASSERT_TRUE(source);
  {
    const auto sender = make_sender(port, 640, 240);
    ASSERT_TRUE(sender);
    send_frames(*sender, 640, 240, 30.0, 0, 15);
    EXPECT_TRUE(recorder.wait([&] { return recorder.count(SourceEventKind::streaming) > 0; }));
  }  // the sender is gone
  EXPECT_TRUE(recorder.wait([&] { return recorder.count(SourceEventKind::stalled) > 0; }));
  std::uint32_t before_loss = 0;
  {
    const std::lock_guard lock(recorder.mutex);
    ASSERT_TRUE(recorder.last_index());
    before_loss = *recorder.last_index();
  }
  const auto sender = make_sender(port, 640, 240);
  ASSERT_TRUE(sender);
  const Sent resumed = send_frames(*sender, 640, 240, 30.0, 100, 20);
  EXPECT_TRUE(recorder.wait([&] { return recorder.count(SourceEventKind::streaming) >= 2; }));
  EXPECT_TRUE(recorder.wait([&] { return recorder.last_index() == resumed.pushed_steady_ns.rbegin()->first; }));
  source->stop();
  const std::lock_guard lock(recorder.mutex);
  // After the first frame (a slow sender start may stall before it): no
  // stall while the first sender streamed, then stalled, then streaming again.
  const auto first_frame = std::find_if(recorder.events.begin(), recorder.events.end(), [](const SourceEvent& e) {
    return e.kind == SourceEventKind::streaming;
  });
  ASSERT_GE(recorder.events.end() - first_frame, 3);
  EXPECT_EQ(first_frame[1].kind, SourceEventKind::stalled);
  EXPECT_EQ(first_frame[2].kind, SourceEventKind::streaming);
  for (const SourceEvent& event : recorder.events) {
    std::printf("%s: %s\n", to_string(event.kind), event.message.c_str());
  }
  EXPECT_NE(first_frame[1].message.find("no frame for"), std::string::npos) << first_frame[1].message;
  EXPECT_EQ(recorder.count(SourceEventKind::lost), 0U) << "a silent UDP source stalls, it is not lost";
  EXPECT_EQ(recorder.count(SourceEventKind::format_changed), 0U);
  EXPECT_GE(source->counters().stalls, 1U);
  // Stamps continue with the new sender's frames.
  bool resumed_seen = false;
  for (const ReceivedStamp& frame : recorder.stamped) {
    if (frame.stamp.frame_index > before_loss) {
      resumed_seen = true;
      EXPECT_GE(frame.stamp.frame_index, 100U);
      EXPECT_EQ(frame.stamp.capture_ns, capture_ns_of(frame.stamp.frame_index));
    }
  }
  EXPECT_TRUE(resumed_seen);
}

TEST(VideoRtp, ANewSizeIsReportedAsAFormatChange) {
  constexpr int port = 56003;
  Recorder recorder;
  const auto source = start_receiver(port, recorder, 5.0);
  ASSERT_TRUE(source);
  {
    const auto sender = make_sender(port, 640, 240);
    ASSERT_TRUE(sender);
    send_frames(*sender, 640, 240, 30.0, 0, 10);
    EXPECT_TRUE(recorder.wait([&] { return recorder.frame_count >= 3; }));
  }
  const auto sender = make_sender(port, 960, 368);
  ASSERT_TRUE(sender);
  const Sent larger = send_frames(*sender, 960, 368, 30.0, 50, 15);
  EXPECT_TRUE(recorder.wait([&] { return recorder.count(SourceEventKind::format_changed) > 0; }));
  EXPECT_TRUE(recorder.wait([&] { return recorder.last_index() == larger.pushed_steady_ns.rbegin()->first; }));
  source->stop();
  const std::lock_guard lock(recorder.mutex);
  ASSERT_EQ(recorder.count(SourceEventKind::format_changed), 1U);
  for (const SourceEvent& event : recorder.events) {
    if (event.kind == SourceEventKind::format_changed) {
      EXPECT_NE(event.message.find("640×240"), std::string::npos) << event.message;
      EXPECT_NE(event.message.find("960×368"), std::string::npos) << event.message;
    }
  }
  EXPECT_EQ(source->counters().format_changes, 1U);
  ASSERT_FALSE(recorder.stamped.empty());
  EXPECT_EQ(recorder.stamped.front().eye_width, 320);
  EXPECT_EQ(recorder.stamped.back().eye_width, 480);
  EXPECT_EQ(recorder.stamped.back().eye_height, 368);
}

TEST(VideoRtp, AFileWrittenByTheSenderReplaysFrameForFrame) {
  constexpr int port = 56004;
  constexpr int frames_in_file = 20;
  const auto file = std::filesystem::temp_directory_path() /
                    ("lapsurgie_replay_" + std::to_string(::getpid()) + ".h264");
  {
    H264SenderOptions options;
    options.width = 640;
    options.height = 240;
    options.fps = 30.0;
    options.file = file;
    auto writer = H264Sender::create(options);
    ASSERT_TRUE(writer) << writer.error().message;
    StampedImage image(640, 240);
    for (std::uint32_t index = 0; index < frames_in_file; ++index) {
      EXPECT_TRUE(writer.value()->push(image.frame(index), capture_ns_of(index)));
    }
    writer.value()->finish();
    EXPECT_EQ(writer.value()->error(), "");
    EXPECT_EQ(writer.value()->counters().frames_pushed, static_cast<std::uint64_t>(frames_in_file));
    EXPECT_EQ(writer.value()->counters().frames_dropped, 0U);
  }
  ASSERT_GT(std::filesystem::file_size(file), 0U);

  Recorder recorder;
  const auto source = start_receiver(port, recorder);
  ASSERT_TRUE(source);
  ReplayOptions replay;
  replay.file = file;
  replay.port = port;
  replay.fps = 60.0;
  replay.seconds = 2.0 * frames_in_file / replay.fps;  // the file twice
  const auto sent = replay_h264_over_rtp(replay);
  ASSERT_TRUE(sent) << sent.error().message;
  EXPECT_EQ(sent.value(), 2U * frames_in_file);
  EXPECT_TRUE(recorder.wait([&] { return recorder.frame_count >= sent.value(); }));
  source->stop();
  std::filesystem::remove(file);

  const std::lock_guard lock(recorder.mutex);
  EXPECT_EQ(recorder.frame_count, sent.value());
  ASSERT_EQ(recorder.stamped.size(), 2U * frames_in_file);
  for (std::size_t i = 0; i < recorder.stamped.size(); ++i) {
    const auto index = static_cast<std::uint32_t>(i % frames_in_file);
    EXPECT_EQ(recorder.stamped[i].stamp.frame_index, index);
    EXPECT_EQ(recorder.stamped[i].stamp.capture_ns, capture_ns_of(index));
  }
}

TEST(VideoRtp, ReplayOfAMissingFileIsAnErrorNamingIt) {
  ReplayOptions replay;
  replay.file = "/nonexistent/lapsurgie.h264";
  replay.port = 56005;
  const auto sent = replay_h264_over_rtp(replay);
  ASSERT_FALSE(sent);
  EXPECT_NE(sent.error().message.find("/nonexistent/lapsurgie.h264"), std::string::npos) << sent.error().message;
}

}  // namespace
}  // namespace lapsurgie::devices::video
