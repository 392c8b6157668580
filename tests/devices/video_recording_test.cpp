// Recording the received H.264 stream (docs/recording.md "Video"): the RTP
// source saves it into Matroska while the display goes on, and RecordedVideo
// reads it back so that the frame at a delivered frame's pts_ns is that very
// frame (its stamp strip says so). Each test on its own UDP port (56040 + n).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "lapsurgie/devices/video/h264_sender.hpp"
#include "lapsurgie/devices/video/recorded_video.hpp"
#include "lapsurgie/devices/video/stereo_source.hpp"
#include "lapsurgie/video/timestamp_strip.hpp"
#include "video_recorder.hpp"

namespace lapsurgie::devices::video {
namespace {

using lapsurgie::video::FrameStamp;
using lapsurgie::video::SourceKind;
using lapsurgie::video::VideoSourceConfig;

constexpr int kWidth = 640;  // side by side: 320-px eyes, the narrowest with a strip
constexpr int kHeight = 240;
constexpr double kFps = 30.0;

std::int64_t capture_ns_of(std::uint32_t index) {
  return lapsurgie::devices::video::test_capture_base_ns() + static_cast<std::int64_t>(index) * 33'333'333LL + index % 5;
}

// Side-by-side I420 with moving content and the stamp strip in the left eye.
class StampedImage {
 public:
  StampedImage() : y_(kWidth * kHeight), u_(kWidth * kHeight / 4, 128), v_(u_.size(), 128) {}
  lapsurgie::video::ConstI420View frame(std::uint32_t index) {
    for (int row = 0; row < kHeight; ++row) {
      for (int x = 0; x < kWidth; ++x) {
        y_[static_cast<std::size_t>(row * kWidth + x)] = static_cast<std::uint8_t>(40 + (x + 2 * row + 5 * index) % 160);
      }
    }
    const lapsurgie::video::I420View image{kWidth, kHeight, y_.data(), kWidth, u_.data(), kWidth / 2,
                                           v_.data(), kWidth / 2};
    lapsurgie::video::I420View left = image;
    left.width = kWidth / 2;
    EXPECT_TRUE(lapsurgie::video::write_timestamp_strip(left, FrameStamp{capture_ns_of(index), index}));
    return image;
  }

 private:
  std::vector<std::uint8_t> y_, u_, v_;
};

struct Delivered {
  std::int64_t pts_ns = -1;
  std::optional<FrameStamp> stamp;
  std::string recording_file;  ///< what the source said at delivery
};

// Every frame's pts, stamp and the recording file at the time; the events.
struct FrameLog {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<Delivered> frames;
  std::vector<SourceEvent> events;
  StereoSource* source = nullptr;  ///< set before start; read in the callback

  SourceCallbacks callbacks() {
    SourceCallbacks callbacks;
    callbacks.on_frame = [this](const StereoFrame& frame) {
      Delivered delivered{frame.pts_ns, frame.stamp, source != nullptr ? source->recording_file() : ""};
      const std::lock_guard lock(mutex);
      frames.push_back(std::move(delivered));
      changed.notify_all();
    };
    callbacks.on_event = [this](const SourceEvent& event) {
      const std::lock_guard lock(mutex);
      events.push_back(event);
      changed.notify_all();
    };
    return callbacks;
  }
  bool wait(const std::function<bool()>& done) {
    std::unique_lock lock(mutex);
    return changed.wait_for(lock, std::chrono::seconds(15), done);
  }
  bool wait_for_index(std::uint32_t index) {
    return wait([&] { return !frames.empty() && frames.back().stamp && frames.back().stamp->frame_index == index; });
  }
};

struct Receiver {
  FrameLog log;
  std::unique_ptr<StereoSource> source;
};

std::unique_ptr<Receiver> start_receiver(int port) {
  auto receiver = std::make_unique<Receiver>();
  VideoSourceConfig config;
  config.kind = SourceKind::rtp_h264;
  config.address = "127.0.0.1";
  config.port = port;
  config.stall_timeout = 5.0;
  auto made = make_stereo_source(config);
  EXPECT_TRUE(made) << made.error().message;
  if (!made) return nullptr;
  receiver->source = std::move(made).value();
  receiver->log.source = receiver->source.get();
  auto started = receiver->source->start(receiver->log.callbacks());
  EXPECT_TRUE(started) << started.error().message;
  return started ? std::move(receiver) : nullptr;
}

std::unique_ptr<H264Sender> make_sender(int port) {
  H264SenderOptions options;
  options.port = port;
  options.width = kWidth;
  options.height = kHeight;
  options.fps = kFps;
  options.bitrate_kbps = 2000;
  auto sender = H264Sender::create(options);
  EXPECT_TRUE(sender) << sender.error().message;
  return sender ? std::move(sender).value() : nullptr;
}

// Frames first, first + 1, … at the sender's rate; returns the last index
// pushed (the encoder may drop a frame when busy: `pushed` lists those sent).
std::uint32_t send_frames(H264Sender& sender, StampedImage& image, std::uint32_t first, int count,
                          std::vector<std::uint32_t>* pushed = nullptr) {
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / kFps));
  auto next = std::chrono::steady_clock::now();
  std::uint32_t last = first;
  for (int n = 0; n < count; ++n) {
    const std::uint32_t index = first + static_cast<std::uint32_t>(n);
    if (sender.push(image.frame(index), capture_ns_of(index))) {
      last = index;
      if (pushed != nullptr) pushed->push_back(index);
    }
    next += period;
    std::this_thread::sleep_until(next);
  }
  return last;
}

std::filesystem::path test_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("lapsurgie_video_recording_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The stamp of a decoded side-by-side BGRx image: its left eye's luma (BT.601).
std::optional<FrameStamp> stamp_of(const DecodedImage& image) {
  const int width = image.width / 2;
  std::vector<std::uint8_t> y(static_cast<std::size_t>(width * image.height));
  std::vector<std::uint8_t> chroma(static_cast<std::size_t>(width * image.height / 4), 128);
  for (int row = 0; row < image.height; ++row) {
    const std::uint8_t* pixel = image.bgrx.data() + static_cast<std::size_t>(row) * image.stride;
    for (int x = 0; x < width; ++x, pixel += 4) {
      const double luma = 16.0 + (24.966 * pixel[0] + 128.553 * pixel[1] + 65.481 * pixel[2]) / 255.0;
      y[static_cast<std::size_t>(row * width + x)] = static_cast<std::uint8_t>(std::clamp(luma + 0.5, 0.0, 255.0));
    }
  }
  const lapsurgie::video::I420View view{width, image.height, y.data(), width, chroma.data(), width / 2,
                                        chroma.data(), width / 2};
  return lapsurgie::video::read_timestamp_strip(view);
}

// Every frame delivered while `file` was recorded decodes from the file, at
// its pts_ns, to its own stamp — except those before the file's first key
// frame (at most one key interval: refused as before the first frame).
// Then the same in a seeded random order (seeks both ways). Returns the
// frames matched.
std::size_t expect_file_matches_live(const std::filesystem::path& file, const std::vector<Delivered>& frames) {
  auto opened = RecordedVideo::open(file);
  EXPECT_TRUE(opened) << opened.error().message;
  if (!opened) return 0;
  RecordedVideo& video = *opened.value();
  EXPECT_GT(video.duration_ns(), 0);
  std::vector<Delivered> recorded;
  for (const Delivered& frame : frames) {
    if (frame.recording_file == file.string() && frame.stamp) recorded.push_back(frame);
  }
  EXPECT_GE(recorded.size(), 40U) << file;
  std::size_t before_first_key_frame = 0;
  std::vector<std::size_t> matched;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    const Delivered& frame = recorded[i];
    auto decoded = video.frame_at(frame.pts_ns);
    if (!decoded) {
      // Only a leading run: the frames before the first key frame.
      EXPECT_TRUE(matched.empty()) << "frame " << frame.stamp->frame_index << ": " << decoded.error().message;
      EXPECT_NE(decoded.error().message.find("before its first frame"), std::string::npos) << decoded.error().message;
      ++before_first_key_frame;
      continue;
    }
    EXPECT_EQ(decoded.value().pts_ns, frame.pts_ns) << "frame " << frame.stamp->frame_index;
    EXPECT_EQ(decoded.value().width, kWidth);
    EXPECT_EQ(decoded.value().height, kHeight);
    const auto stamp = stamp_of(decoded.value());
    EXPECT_TRUE(stamp) << "no stamp in the decoded frame at " << frame.pts_ns;
    if (stamp) EXPECT_EQ(*stamp, *frame.stamp) << "at pts " << frame.pts_ns;
    matched.push_back(i);
  }
  EXPECT_LE(before_first_key_frame, static_cast<std::size_t>(kFps) + 1) << "a key frame comes every second";
  EXPECT_GE(matched.size(), 30U);
  const unsigned seed = std::random_device{}();
  std::printf("%s: %zu frames matched, %zu before the first key frame; random order seed %u\n",
              file.filename().c_str(), matched.size(), before_first_key_frame, seed);
  std::mt19937 random(seed);
  std::shuffle(matched.begin(), matched.end(), random);
  matched.resize(std::min<std::size_t>(matched.size(), 12));
  for (const std::size_t i : matched) {
    auto decoded = video.frame_at(recorded[i].pts_ns);
    EXPECT_TRUE(decoded) << decoded.error().message;
    if (!decoded) continue;
    const auto stamp = stamp_of(decoded.value());
    EXPECT_TRUE(stamp) << "seed " << seed;
    if (stamp) EXPECT_EQ(*stamp, *recorded[i].stamp) << "seed " << seed << ", pts " << recorded[i].pts_ns;
  }
  return matched.size();
}

TEST(VideoRecording, FramesAtTheirPtsInTheFileAreTheFramesDeliveredLive) {
  constexpr int port = 56041;
  const auto dir = test_dir("live");
  const auto file = dir / "video_0.mkv";
  const auto receiver = start_receiver(port);
  ASSERT_TRUE(receiver);
  const auto sender = make_sender(port);
  ASSERT_TRUE(sender);
  StampedImage image;
  std::vector<std::uint32_t> pushed;
  send_frames(*sender, image, 0, 15, &pushed);
  ASSERT_TRUE(receiver->log.wait([&] { return receiver->log.frames.size() >= 5; }));
  ASSERT_TRUE(receiver->source->start_recording(file.string()));
  EXPECT_EQ(receiver->source->recording_file(), file.string());
  const std::uint32_t last_recorded = send_frames(*sender, image, 15, 90, &pushed);  // 3 s: two key frames or more
  ASSERT_TRUE(receiver->log.wait_for_index(last_recorded));
  receiver->source->stop_recording();
  EXPECT_EQ(receiver->source->recording_file(), "");
  const std::uint32_t last = send_frames(*sender, image, 105, 15, &pushed);
  ASSERT_TRUE(receiver->log.wait_for_index(last));
  receiver->source->stop();

  const std::lock_guard lock(receiver->log.mutex);
  // The display never waited for the file: every frame sent came, in order.
  std::vector<std::uint32_t> shown;
  for (const Delivered& frame : receiver->log.frames) {
    if (!frame.stamp) continue;
    EXPECT_GE(frame.pts_ns, 0);
    shown.push_back(frame.stamp->frame_index);
  }
  EXPECT_EQ(shown, pushed) << "a frame missing or out of order on the display";
  ASSERT_TRUE(std::filesystem::exists(file));
  expect_file_matches_live(file, receiver->log.frames);
  std::filesystem::remove_all(dir);
}

TEST(VideoRecording, RecordingStoppedAndStartedAgainGivesASecondPlayableFile) {
  constexpr int port = 56042;
  const auto dir = test_dir("again");
  const auto first = dir / "video_0.mkv";
  const auto second = dir / "video_1.mkv";
  const auto receiver = start_receiver(port);
  ASSERT_TRUE(receiver);
  const auto sender = make_sender(port);
  ASSERT_TRUE(sender);
  StampedImage image;
  send_frames(*sender, image, 0, 10);
  ASSERT_TRUE(receiver->source->start_recording(first.string()));
  std::uint32_t last = send_frames(*sender, image, 10, 75);
  ASSERT_TRUE(receiver->log.wait_for_index(last));
  receiver->source->stop_recording();
  ASSERT_TRUE(receiver->source->start_recording(second.string()));
  EXPECT_EQ(receiver->source->recording_file(), second.string());
  last = send_frames(*sender, image, 85, 75);
  ASSERT_TRUE(receiver->log.wait_for_index(last));
  receiver->source->stop_recording();
  receiver->source->stop();

  const std::lock_guard lock(receiver->log.mutex);
  EXPECT_GE(expect_file_matches_live(first, receiver->log.frames), 1U);
  EXPECT_GE(expect_file_matches_live(second, receiver->log.frames), 1U);
  std::filesystem::remove_all(dir);
}

// identity fails the pipeline after so many buffers, again after each
// rebuild: a loss and a restart every ~3 s while recording.
TEST(VideoRecording, APipelineRebuiltAfterALossContinuesIntoTheNextNumberedFile) {
  constexpr int port = 56046;
  const auto dir = test_dir("restart");
  const auto receiver = std::make_unique<Receiver>();
  VideoSourceConfig config;
  config.kind = SourceKind::rtp_h264;
  config.port = port;
  config.stall_timeout = 5.0;
  config.restart_interval = 0.1;
  config.pipeline = "udpsrc name=udp address=127.0.0.1 port=" + std::to_string(port) +
                    " caps=\"application/x-rtp,media=video,clock-rate=90000,encoding-name=H264,payload=96\" ! "
                    "rtph264depay ! h264parse config-interval=-1 ! identity error-after=90 ! "
                    "tee name=h264_tee allow-not-linked=true ! avdec_h264 ! videoconvert ! video/x-raw,format=I420 ! "
                    "appsink name=sink";
  auto made = make_stereo_source(config);
  ASSERT_TRUE(made) << made.error().message;
  receiver->source = std::move(made).value();
  receiver->log.source = receiver->source.get();
  ASSERT_TRUE(receiver->source->start(receiver->log.callbacks()));
  const auto first = dir / "video_0.mkv";
  const auto second = dir / "video_0_1.mkv";
  ASSERT_TRUE(receiver->source->start_recording(first.string()));
  const auto sender = make_sender(port);
  ASSERT_TRUE(sender);
  StampedImage image;
  send_frames(*sender, image, 0, 200);  // 6.7 s: losses after frames ~90 and ~180
  EXPECT_TRUE(receiver->log.wait([&] {
    return std::any_of(receiver->log.frames.begin(), receiver->log.frames.end(),
                       [&](const Delivered& frame) { return frame.recording_file == second.string(); });
  }));
  receiver->source->stop_recording();
  receiver->source->stop();

  const std::lock_guard lock(receiver->log.mutex);
  bool continued = false;
  for (const SourceEvent& event : receiver->log.events) {
    if (event.kind == SourceEventKind::started &&
        event.message.find("recording continues into " + second.string()) != std::string::npos) {
      continued = true;
    }
  }
  EXPECT_TRUE(continued) << "the started event names the next file";
  EXPECT_GE(expect_file_matches_live(first, receiver->log.frames), 1U);
  EXPECT_GE(expect_file_matches_live(second, receiver->log.frames), 1U);
  std::filesystem::remove_all(dir);
}

TEST(VideoRecording, ASecondStartWhileRecordingIsRefusedNamingTheFileInUse) {
  constexpr int port = 56043;
  const auto dir = test_dir("twice");
  const auto receiver = start_receiver(port);
  ASSERT_TRUE(receiver);
  ASSERT_TRUE(receiver->source->start_recording((dir / "video_0.mkv").string()));
  const auto again = receiver->source->start_recording((dir / "other.mkv").string());
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("already recording"), std::string::npos) << again.error().message;
  EXPECT_NE(again.error().message.find("video_0.mkv"), std::string::npos) << again.error().message;
  EXPECT_EQ(receiver->source->recording_file(), (dir / "video_0.mkv").string());
  EXPECT_FALSE(std::filesystem::exists(dir / "other.mkv"));
  receiver->source->stop_recording();
  EXPECT_EQ(receiver->source->recording_file(), "");
  receiver->source->stop();
  std::filesystem::remove_all(dir);
}

TEST(VideoRecording, StopWhileNotRecordingIsANoOpAndTheStreamGoesOn) {
  constexpr int port = 56044;
  const auto receiver = start_receiver(port);
  ASSERT_TRUE(receiver);
  receiver->source->stop_recording();
  EXPECT_EQ(receiver->source->recording_file(), "");
  const auto sender = make_sender(port);
  ASSERT_TRUE(sender);
  StampedImage image;
  const std::uint32_t last = send_frames(*sender, image, 0, 20);
  EXPECT_TRUE(receiver->log.wait_for_index(last));
  receiver->source->stop_recording();
  receiver->source->stop();
  receiver->source->stop_recording();  // after the source stopped too
  const std::lock_guard lock(receiver->log.mutex);
  for (const SourceEvent& event : receiver->log.events) {
    EXPECT_NE(event.kind, SourceEventKind::lost) << event.message;
  }
}

TEST(VideoRecording, RefusedForTheTestPatternWhichReceivesNoH264) {
  VideoSourceConfig config;
  config.kind = SourceKind::test_pattern;
  config.eye_width = 320;
  config.eye_height = 240;
  auto made = make_stereo_source(config);
  ASSERT_TRUE(made) << made.error().message;
  const auto dir = test_dir("pattern");
  const auto refused = made.value()->start_recording((dir / "video_0.mkv").string());
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("test"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find("no H.264"), std::string::npos) << refused.error().message;
  EXPECT_EQ(made.value()->recording_file(), "");
  EXPECT_FALSE(std::filesystem::exists(dir / "video_0.mkv"));
  std::filesystem::remove_all(dir);
}

TEST(VideoRecording, ARecordingIntoAMissingDirectoryIsRefusedNamingIt) {
  const auto receiver = start_receiver(56045);
  ASSERT_TRUE(receiver);
  const auto refused = receiver->source->start_recording("/nonexistent/lapsurgie/video_0.mkv");
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("/nonexistent/lapsurgie"), std::string::npos) << refused.error().message;
  EXPECT_EQ(receiver->source->recording_file(), "");
  receiver->source->stop();
}

TEST(VideoRecording, OpeningAMissingOrBrokenFileIsAnErrorNamingIt) {
  const auto missing = RecordedVideo::open("/nonexistent/video_0.mkv");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/video_0.mkv"), std::string::npos) << missing.error().message;
  const auto dir = test_dir("broken");
  const auto broken = dir / "video_0.mkv";
  {
    std::FILE* out = std::fopen(broken.c_str(), "wb");
    ASSERT_NE(out, nullptr);
    std::fputs("not a matroska file", out);
    std::fclose(out);
  }
  const auto opened = RecordedVideo::open(broken);
  ASSERT_FALSE(opened);
  EXPECT_NE(opened.error().message.find(broken.string()), std::string::npos) << opened.error().message;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lapsurgie::devices::video
