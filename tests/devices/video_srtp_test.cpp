// SRTP on the endoscope stream (docs/security.md "Video (SRTP)"), end to end
// on loopback with the real encoder, srtpenc/srtpdec and decoder: a stream
// with the right key is shown; plain RTP and SRTP with another key sent to
// the same port never reach the appsink, and their packets are counted as
// rejected; the key file rules and the keystore's key. Each test on its own
// UDP port (56020 + n).
#include <gst/gst.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "lapsurgie/devices/video/h264_sender.hpp"
#include "lapsurgie/devices/video/srtp_key.hpp"
#include "lapsurgie/devices/video/stereo_source.hpp"
#include "video_recorder.hpp"

namespace lapsurgie::devices::video {
namespace {

using lapsurgie::video::SourceKind;
using lapsurgie::video::VideoSourceConfig;
namespace fs = std::filesystem;

constexpr int kWidth = 640;  // side by side: 320 px per eye
constexpr int kHeight = 240;
constexpr const char* kKey = "00112233445566778899aabbccddeeff00112233445566778899aabbccdd";
constexpr const char* kOtherKey = "ffeeddccbbaa99887766554433221100ffeeddccbbaa9988776655443322";

// A private directory per test, removed at the end.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "lapsurgie-srtp-XXXXXX").string();
    path = ::mkdtemp(pattern.data());
  }
  ~TempDir() { fs::remove_all(path); }
};

std::string write_file(const fs::path& path, const std::string& text, mode_t mode = 0600) {
  std::ofstream(path) << text;
  ::chmod(path.c_str(), mode);
  return path.string();
}

// Frames with moving content, pushed at 30 fps (the sender's clock).
void send_frames(H264Sender& sender, int count) {
  std::vector<std::uint8_t> y(kWidth * kHeight), uv(kWidth * kHeight / 4, 128);
  auto next = std::chrono::steady_clock::now();
  for (int n = 0; n < count; ++n) {
    for (int i = 0; i < kWidth * kHeight; ++i) y[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>((i + 5 * n) % 200);
    const lapsurgie::video::I420View image{kWidth, kHeight, y.data(), kWidth, uv.data(), kWidth / 2,
                                           uv.data(), kWidth / 2};
    sender.push(image, 0);
    next += std::chrono::milliseconds(33);
    std::this_thread::sleep_until(next);
  }
}

std::unique_ptr<H264Sender> make_sender(int port, const std::string& key_file) {
  H264SenderOptions options;
  options.port = port;
  options.width = kWidth;
  options.height = kHeight;
  options.fps = 30.0;
  options.bitrate_kbps = 2000;
  options.srtp_key_file = key_file;
  auto sender = H264Sender::create(options);
  EXPECT_TRUE(sender) << sender.error().message;
  return sender ? std::move(sender).value() : nullptr;
}

VideoSourceConfig srtp_config(int port, const std::string& key_file) {
  VideoSourceConfig config;
  config.kind = SourceKind::rtp_h264;
  config.address = "127.0.0.1";
  config.port = port;
  config.srtp = true;
  config.srtp_key_file = key_file;
  return config;
}

std::unique_ptr<StereoSource> start_receiver(const VideoSourceConfig& config, SourceRecorder& recorder) {
  auto made = make_stereo_source(config);
  EXPECT_TRUE(made) << made.error().message;
  if (!made) return nullptr;
  auto started = made.value()->start(recorder.callbacks());
  EXPECT_TRUE(started) << started.error().message;
  EXPECT_TRUE(recorder.wait([&] { return recorder.count(SourceEventKind::started) > 0; }));
  return std::move(made).value();
}

// A forged stream is sent to an SRTP source: once the socket has seen its
// packets, none passed srtpdec and no frame was delivered.
void expect_forged_stream_refused(int port, const std::string& sender_key_file) {
  TempDir dir;
  const std::string key_file = write_file(dir.path / "srtp.key", std::string(kKey) + "\n");
  SourceRecorder recorder;
  recorder.keep = 0;
  const auto source = start_receiver(srtp_config(port, key_file), recorder);
  ASSERT_TRUE(source);
  const auto forger = make_sender(port, sender_key_file);
  ASSERT_TRUE(forger);
  send_frames(*forger, 45);  // 1.5 s: many IDR frames' worth of packets
  // Bounded wait for the socket to have seen them (not a sleep as an assertion).
  EXPECT_TRUE(recorder.wait([&] { return source->counters().rtp_packets >= 45; }, std::chrono::seconds(10)));
  const SourceCounters counters = source->counters();
  source->stop();
  std::printf("forged: %llu packets received, %llu rejected, %llu frames\n",
              static_cast<unsigned long long>(counters.rtp_packets),
              static_cast<unsigned long long>(counters.srtp_rejected_packets),
              static_cast<unsigned long long>(counters.frames));
  EXPECT_TRUE(counters.srtp);
  EXPECT_EQ(counters.frames, 0U);
  EXPECT_EQ(recorder.frame_count, 0U) << "a forged frame reached the appsink";
  EXPECT_EQ(recorder.count(SourceEventKind::streaming), 0U);
  EXPECT_GT(counters.srtp_rejected_packets, 0U);
  EXPECT_GE(counters.srtp_rejected_packets + 1, counters.rtp_packets) << "every forged packet is rejected";
}

TEST(VideoSrtp, AStreamWithTheRightKeyIsShown) {
  constexpr int port = 56021;
  TempDir dir;
  const std::string key_file = write_file(dir.path / "srtp.key", std::string(kKey) + "\n");
  SourceRecorder recorder;
  recorder.keep = 0;
  const auto source = start_receiver(srtp_config(port, key_file), recorder);
  ASSERT_TRUE(source);
  EXPECT_NE(source->description().find("srtpdec"), std::string::npos) << source->description();
  EXPECT_EQ(source->description().find(kKey), std::string::npos) << "the key is never in the description";
  const auto sender = make_sender(port, key_file);
  ASSERT_TRUE(sender);
  send_frames(*sender, 30);
  EXPECT_TRUE(recorder.wait([&] { return recorder.frame_count >= 10; }));
  const SourceCounters counters = source->counters();
  source->stop();
  EXPECT_TRUE(counters.srtp);
  EXPECT_GE(counters.frames, 10U);
  EXPECT_EQ(counters.srtp_rejected_packets, 0U);
  EXPECT_GE(recorder.count(SourceEventKind::streaming), 1U);
}

TEST(VideoSrtp, PlainRtpIsNotShownAndItsPacketsAreCountedRejected) {
  expect_forged_stream_refused(56022, "");
}

TEST(VideoSrtp, SrtpWithAnotherKeyIsNotShownAndItsPacketsAreCountedRejected) {
  TempDir dir;
  expect_forged_stream_refused(56023, write_file(dir.path / "other.key", kOtherKey));
}

TEST(VideoSrtp, ForgedPacketsAmongTheGenuineStreamAreDroppedWhileItIsShown) {
  constexpr int port = 56024;
  TempDir dir;
  const std::string key_file = write_file(dir.path / "srtp.key", std::string(kKey) + "\n");
  SourceRecorder recorder;
  recorder.keep = 0;
  const auto source = start_receiver(srtp_config(port, key_file), recorder);
  ASSERT_TRUE(source);
  const auto genuine = make_sender(port, key_file);
  const auto forger = make_sender(port, "");
  ASSERT_TRUE(genuine && forger);
  std::thread forging([&] { send_frames(*forger, 30); });
  send_frames(*genuine, 30);
  forging.join();
  EXPECT_TRUE(recorder.wait([&] { return recorder.frame_count >= 10; }));
  EXPECT_TRUE(recorder.wait([&] { return source->counters().srtp_rejected_packets > 0; }, std::chrono::seconds(5)));
  const SourceCounters counters = source->counters();
  source->stop();
  EXPECT_EQ(recorder.count(SourceEventKind::format_changed), 0U);
  EXPECT_EQ(recorder.count(SourceEventKind::lost), 0U);
  std::printf("genuine + forged: %llu packets, %llu rejected, %llu frames\n",
              static_cast<unsigned long long>(counters.rtp_packets),
              static_cast<unsigned long long>(counters.srtp_rejected_packets),
              static_cast<unsigned long long>(counters.frames));
}

GstPadProbeReturn count_packet(GstPad* /*pad*/, GstPadProbeInfo* /*info*/, gpointer counter) {
  static_cast<std::atomic<int>*>(counter)->fetch_add(1);
  return GST_PAD_PROBE_OK;
}

// A console that joins after the sender's sequence number wrapped (ROC 1)
// still finds the stream: the sender starts at sequence 65500, the receiver
// after it has sent well past 65535.
TEST(VideoSrtp, AReceiverJoiningAfterASequenceWrapFindsTheRolloverCounter) {
  constexpr int port = 56026;
  TempDir dir;
  const std::string key_file = write_file(dir.path / "srtp.key", std::string(kKey) + "\n");
  ensure_gstreamer();
  const std::string description =
      std::string("videotestsrc is-live=true pattern=ball ! video/x-raw,width=640,height=240,framerate=30/1 ! "
                  "x264enc tune=zerolatency speed-preset=ultrafast key-int-max=15 ! "
                  "rtph264pay seqnum-offset=65500 pt=96 config-interval=-1 mtu=400 ! srtpenc key=") +
      kKey + " ! udpsink name=udp host=127.0.0.1 port=" + std::to_string(port) + " sync=false async=false";
  GError* error = nullptr;
  GstElement* sender = gst_parse_launch(description.c_str(), &error);
  ASSERT_EQ(error, nullptr) << error->message;
  std::atomic<int> sent{0};
  GstElement* udp = gst_bin_get_by_name(GST_BIN(sender), "udp");
  GstPad* pad = gst_element_get_static_pad(udp, "sink");
  gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, &count_packet, &sent, nullptr);
  gst_object_unref(pad);
  gst_object_unref(udp);
  ASSERT_NE(gst_element_set_state(sender, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);
  SourceRecorder recorder;
  recorder.keep = 0;
  // Bounded wait until the sender is past the wrap (36 packets).
  EXPECT_TRUE(recorder.wait([&] { return sent.load() > 200; }, std::chrono::seconds(10)));
  const auto source = start_receiver(srtp_config(port, key_file), recorder);
  EXPECT_TRUE(source);
  if (source) {
    EXPECT_TRUE(recorder.wait([&] { return recorder.frame_count >= 10; }));
    const SourceCounters counters = source->counters();
    source->stop();
    std::printf("joined after the wrap: %llu packets, %llu rejected (ROC search), %llu frames\n",
                static_cast<unsigned long long>(counters.rtp_packets),
                static_cast<unsigned long long>(counters.srtp_rejected_packets),
                static_cast<unsigned long long>(counters.frames));
    EXPECT_GT(counters.srtp_rejected_packets, 0U) << "ROC 0 was tried first";
  }
  gst_element_set_state(sender, GST_STATE_NULL);
  gst_object_unref(sender);
}

// The refusal of load_srtp_key for a file with `text` and `mode`.
std::string refusal_of(const TempDir& dir, const std::string& name, const std::string& text, mode_t mode = 0600) {
  const std::string path = write_file(dir.path / name, text, mode);
  auto key = load_srtp_key(path);
  return key ? std::string() : key.error().message;
}

TEST(SrtpKeyFile, KeyFileRulesAreEnforcedNamingTheFileAndTheRule) {
  TempDir dir;
  const std::string rule = "an SRTP key file must be one line of exactly 60 hex digits";
  auto good = load_srtp_key(write_file(dir.path / "good.key", std::string(kKey) + "\n"));
  ASSERT_TRUE(good) << good.error().message;
  EXPECT_EQ(good->bytes[0], 0x00);
  EXPECT_EQ(good->bytes[1], 0x11);
  EXPECT_EQ(good->bytes[29], 0xdd);
  EXPECT_TRUE(load_srtp_key(write_file(dir.path / "bare.key", kKey)));  // no final newline
  EXPECT_TRUE(load_srtp_key(write_file(dir.path / "strict.key", kKey, 0400)));

  const std::string shorter = refusal_of(dir, "short.key", std::string(kKey).substr(0, 58) + "\n");
  EXPECT_NE(shorter.find((dir.path / "short.key").string()), std::string::npos) << shorter;
  EXPECT_NE(shorter.find(rule), std::string::npos) << shorter;
  EXPECT_NE(shorter.find("it has 58 characters"), std::string::npos) << shorter;
  const std::string longer = refusal_of(dir, "long.key", std::string(kKey) + "00\n");
  EXPECT_NE(longer.find("it has 62 characters"), std::string::npos) << longer;
  const std::string two_lines = refusal_of(dir, "lines.key", std::string(kKey) + "\n" + kKey + "\n");
  EXPECT_NE(two_lines.find(rule), std::string::npos) << two_lines;

  std::string bad = kKey;
  bad[10] = 'g';
  const std::string non_hex = refusal_of(dir, "nonhex.key", bad + "\n");
  EXPECT_NE(non_hex.find((dir.path / "nonhex.key").string()), std::string::npos) << non_hex;
  EXPECT_NE(non_hex.find("character 11 is not a hex digit"), std::string::npos) << non_hex;
  EXPECT_EQ(non_hex.find(bad), std::string::npos) << "the key is never in a message";

  const std::string readable = refusal_of(dir, "open.key", std::string(kKey) + "\n", 0644);
  EXPECT_NE(readable.find((dir.path / "open.key").string()), std::string::npos) << readable;
  EXPECT_NE(readable.find("readable by its owner only (mode 0600 or stricter; it is 0644)"), std::string::npos)
      << readable;
  EXPECT_EQ(readable.find(kKey), std::string::npos);
  EXPECT_NE(refusal_of(dir, "group.key", std::string(kKey) + "\n", 0640).find("it is 0640"), std::string::npos);
  const auto absent = load_srtp_key((dir.path / "absent.key").string());
  ASSERT_FALSE(absent);
  EXPECT_NE(absent.error().message.find("absent.key: cannot read the SRTP key file"), std::string::npos);
}

TEST(SrtpKeyFile, ABadKeyFileRefusesTheSourceAndTheSender) {
  TempDir dir;
  const std::string open_key = write_file(dir.path / "open.key", std::string(kKey) + "\n", 0644);
  const auto source = make_stereo_source(srtp_config(56025, open_key));
  ASSERT_FALSE(source);
  EXPECT_NE(source.error().message.find("open.key: an SRTP key file must be readable by its owner only"),
            std::string::npos)
      << source.error().message;
  VideoSourceConfig keyless = srtp_config(56025, "");
  const auto no_key = make_stereo_source(keyless);
  ASSERT_FALSE(no_key);
  EXPECT_NE(no_key.error().message.find("srtp_key_file: required"), std::string::npos);
  H264SenderOptions options;
  options.port = 56025;
  options.width = kWidth;
  options.height = kHeight;
  options.srtp_key_file = open_key;
  const auto sender = H264Sender::create(options);
  ASSERT_FALSE(sender);
  EXPECT_NE(sender.error().message.find("open.key"), std::string::npos) << sender.error().message;
}

TEST(SrtpKeyFile, TheKeystoreKeyIsCreatedOncePrivateAndRandom) {
  TempDir dir;
  const auto created = ensure_keystore_srtp_key(dir.path.string());
  ASSERT_TRUE(created) << created.error().message;
  EXPECT_EQ(*created, (dir.path / "video" / "srtp.key").string());
  EXPECT_EQ(keystore_srtp_key_path(dir.path.string() + "/"), *created);
  struct stat status{};
  ASSERT_EQ(::stat(created->c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 0777, 0600U);
  ASSERT_EQ(::stat((dir.path / "video").c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 0077, 0U);
  const auto first = load_srtp_key(*created);
  ASSERT_TRUE(first) << first.error().message;
  // Present: kept as it is.
  const auto again = ensure_keystore_srtp_key(dir.path.string());
  ASSERT_TRUE(again);
  EXPECT_EQ(load_srtp_key(*again)->bytes, first->bytes);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path / "video"), fs::directory_iterator{}), 1)
      << "no temporary file is left";
  // Another keystore: another key.
  TempDir other;
  const auto second = ensure_keystore_srtp_key(other.path.string());
  ASSERT_TRUE(second);
  EXPECT_NE(load_srtp_key(*second)->bytes, first->bytes);
  // A key made readable to others is refused, as is a keystore that does not exist.
  ::chmod(created->c_str(), 0644);
  const auto opened = ensure_keystore_srtp_key(dir.path.string());
  ASSERT_FALSE(opened);
  EXPECT_NE(opened.error().message.find("mode 0600 or stricter"), std::string::npos);
  const auto missing = ensure_keystore_srtp_key((dir.path / "nope").string());
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("not a directory"), std::string::npos);
}

TEST(VideoSrtp, TheSrtpPipelineIsDescribedWithoutItsKey) {
  TempDir dir;
  const std::string key_file = write_file(dir.path / "srtp.key", std::string(kKey) + "\n");
  const std::string description = pipeline_description(srtp_config(5600, key_file));
  EXPECT_NE(description.find("caps=\"application/x-srtp,"), std::string::npos) << description;
  EXPECT_NE(description.find("! srtpdec name=srtp ! rtph264depay"), std::string::npos) << description;
  EXPECT_EQ(description.find(kKey), std::string::npos);
  VideoSourceConfig plain = srtp_config(5600, "");
  plain.srtp = false;
  EXPECT_EQ(pipeline_description(plain).find("srtp"), std::string::npos);
  plain.pipeline = "udpsrc port=5600 ! srtpdec ! rtph264depay ! avdec_h264 ! appsink name=sink";
  const auto keyless = make_stereo_source(plain);
  ASSERT_FALSE(keyless);
  EXPECT_NE(keyless.error().message.find("has an srtpdec but srtp is off"), std::string::npos);
}

}  // namespace
}  // namespace lapsurgie::devices::video
