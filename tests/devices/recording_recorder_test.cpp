// The session recorder without a DDS peer (docs/recording.md "Topics and
// the recorder"): the telemetry ring, the master inputs (and the master
// topics it writes itself without a DDS master), the journal and the video
// frames go into the bag and come back from read_recording exactly; a full
// queue counts drops; a full disk stops the recording, not the caller.
// DDS domain 229 (loopback); the others use an invalid domain: no DDS at all.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sys/statvfs.h>

#include "dds_test_support.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie_msgs/msg/LoopTelemetryPubSubTypes.h"
#include "lapsurgie/devices/recording/recording_reader.hpp"
#include "lapsurgie/recording/bag_reader.hpp"
#include "dds/conversions.hpp"
#include "recording/message_codec.hpp"
#include "recording_test_support.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace lapsurgie::devices::recording {
namespace {

using lapsurgie::recording::BagMessage;
using lapsurgie::recording::BagReader;
using lapsurgie::recording::JournalEntry;
using lapsurgie::recording::JournalKind;
using teleop::Arm;
using testing::distinctive_record;
using testing::options_for;
using testing::start_recorder;
using testing::TempDir;

constexpr int kNoDds = 999;  // not a valid domain: the recorder has no DDS topics

std::unique_ptr<teleop::TeleopLoopThread::Telemetry> make_ring() {
  return std::make_unique<teleop::TeleopLoopThread::Telemetry>();
}

std::vector<BagMessage> messages_of(const std::filesystem::path& dir, const std::string& topic) {
  auto reader = BagReader::open(dir);
  if (!reader) throw std::runtime_error(reader.error().message);
  std::vector<BagMessage> all;
  auto read = (*reader)->for_each({topic}, [&](const BagMessage& m) {
    all.push_back(m);
    all.back().topic = nullptr;  // the reader goes away
    return true;
  });
  if (!read) throw std::runtime_error(read.error().message);
  return all;
}

teleop::MasterSample master_sample(int k, Arm arm) {
  teleop::MasterSample s;
  const double sign = arm == Arm::left ? 1.0 : -1.0;
  s.t = 0.5 + 0.001 * k;
  s.master_T_m = Eigen::Isometry3d::Identity();
  s.master_T_m.linear() = Eigen::AngleAxisd(0.01 * k + 0.2, Eigen::Vector3d(0.3, sign, 0.5).normalized()).toRotationMatrix();
  s.master_T_m.translation() = Eigen::Vector3d(0.01 * k, sign * 0.2, -0.05 * k);
  s.gripper = 0.3 + 0.002 * k;
  s.stamp_ns = 1'766'000'001'000'000'000 + std::int64_t{k} * 1'000'003;
  s.receive_wall_ns = 1'766'000'001'000'500'000 + std::int64_t{k} * 1'000'001;
  s.gripper_valid = k % 5 != 0;
  if (k % 3 == 0) s.gripper_t = s.t - 0.0004;
  return s;
}

TEST(SessionRecorderTelemetry, EveryRingRecordComesBackByteForByte) {
  const std::uint64_t seed = 20261224;
  std::printf("seed %llu\n", static_cast<unsigned long long>(seed));
  std::mt19937_64 rng(seed);
  TempDir tmp;
  auto ring = make_ring();
  std::mt19937_64 before_rng(seed + 1);
  for (std::uint64_t k = 0; k < 5; ++k) ring->push(distinctive_record(1'000'000 + k, before_rng));  // before start: not recorded
  auto recorder = start_recorder(options_for(tmp.path() / "bag", 229), *ring);
  std::vector<teleop::TelemetryRecord> pushed;
  for (std::uint64_t k = 0; k < 3000; ++k) {
    pushed.push_back(distinctive_record(k, rng));
    ring->push(pushed.back());
  }
  recorder->stop();
  const RecorderStatus status = recorder->status();
  EXPECT_FALSE(status.recording);
  EXPECT_EQ(status.dropped, 0u);
  EXPECT_EQ(status.per_topic.at("/lapsurgie/console/telemetry"), pushed.size());

  auto recording = read_recording(tmp.path() / "bag");
  ASSERT_TRUE(recording) << recording.error().message;
  EXPECT_EQ(recording->undecodable, 0u);
  ASSERT_EQ(recording->cycles.size(), pushed.size());
  for (std::size_t i = 0; i < pushed.size(); ++i) {
    const RecordedCycle& got = recording->cycles[i];
    ASSERT_EQ(got.record.cycle, pushed[i].cycle) << i;
    EXPECT_EQ(got.wall_ns, testing::loop_to_wall(pushed[i].t)) << i;
    EXPECT_EQ(std::memcmp(&got.record, &pushed[i], sizeof(teleop::TelemetryRecord)), 0) << "cycle " << i;
  }
  // Spot checks that say which field, should the bytes differ.
  EXPECT_EQ(recording->cycles[7].record.arms[1].theta2, pushed[7].arms[1].theta2);
  EXPECT_EQ(recording->cycles[7].record.inputs.arms[0].master_posted, pushed[7].inputs.arms[0].master_posted);
  EXPECT_EQ(recording->cycles[7].record.inputs.frame_presented_t, pushed[7].inputs.frame_presented_t);

  // The header stamp is the cycle's wall time too.
  const auto raw = messages_of(tmp.path() / "bag", "/lapsurgie/console/telemetry");
  ASSERT_EQ(raw.size(), pushed.size());
  lapsurgie_msgs::msg::LoopTelemetry first;
  ASSERT_TRUE(from_cdr<lapsurgie_msgs::msg::LoopTelemetryPubSubType>(raw[0].data, first));
  EXPECT_EQ(dds::to_nanoseconds(first.header().stamp()), testing::loop_to_wall(pushed[0].t));
  EXPECT_EQ(raw[0].timestamp_ns, testing::loop_to_wall(pushed[0].t));
}

TEST(SessionRecorderFeeds, MasterInputsJournalAndVideoFramesComeBack) {
  TempDir tmp;
  auto ring = make_ring();
  auto recorder = start_recorder(options_for(tmp.path() / "bag", kNoDds), *ring);
  // No DDS domain: every DDS topic is named as not recorded, with the reason.
  const RecorderStatus started = recorder->status();
  EXPECT_TRUE(started.recording);
  ASSERT_FALSE(started.topics_not_recorded.empty());
  EXPECT_NE(started.topics_not_recorded.front().find("/lapsurgie/left/servo_cp"), std::string::npos)
      << started.topics_not_recorded.front();

  std::vector<std::pair<Arm, teleop::MasterSample>> sent;
  for (int k = 0; k < 40; ++k) {
    const Arm arm = k % 2 == 0 ? Arm::left : Arm::right;
    sent.emplace_back(arm, master_sample(k, arm));
    recorder->on_master_input(arm, static_cast<std::uint64_t>(k / 2 + 1), sent.back().second);
  }
  std::vector<JournalEntry> journal;
  for (int k = 0; k < 3; ++k) {
    JournalEntry e;
    e.wall_ns = 1'766'000'002'000'000'000 + k;
    e.loop_t = k == 1 ? -1.0 : 0.25 * k;
    e.kind = k == 2 ? JournalKind::operator_action : JournalKind::event;
    e.arm = k == 0 ? "left" : "";
    e.name = "name_" + std::to_string(k);
    e.message = "message \"" + std::to_string(k) + "\"";
    if (k == 2) e.detail = {{"scale", 0.4}, {"list", {1, 2, 3}}};
    journal.push_back(e);
    recorder->on_journal(e);
  }
  RecordedVideoFrame frame;
  frame.wall_ns = 1'766'000'003'000'000'000;
  frame.file = "video_0.mkv";
  frame.source_sequence = 41;
  frame.pts_ns = 1'366'666'667;
  frame.first_packet_wall_ns = frame.wall_ns - 9'000'000;
  frame.stamp_valid = true;
  frame.stamp_capture_ns = frame.wall_ns - 60'000'000;
  frame.stamp_frame_index = 4100;
  frame.eye_width = 1280;
  frame.eye_height = 720;
  recorder->on_video_frame(frame);
  recorder->stop();
  EXPECT_EQ(recorder->status().video_file, "video_0.mkv");

  auto recording = read_recording(tmp.path() / "bag");
  ASSERT_TRUE(recording) << recording.error().message;
  EXPECT_EQ(recording->undecodable, 0u);
  ASSERT_EQ(recording->master_inputs.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    SCOPED_TRACE(i);
    const RecordedMasterInput& got = recording->master_inputs[i];
    const teleop::MasterSample& want = sent[i].second;
    EXPECT_EQ(got.arm, sent[i].first);
    EXPECT_EQ(got.index, i / 2 + 1);
    EXPECT_EQ(got.sample.t, want.t);
    EXPECT_EQ(got.sample.stamp_ns, want.stamp_ns);
    EXPECT_EQ(got.sample.receive_wall_ns, want.receive_wall_ns);
    EXPECT_EQ(got.sample.gripper, want.gripper);
    EXPECT_EQ(got.sample.gripper_valid, want.gripper_valid);
    EXPECT_EQ(got.sample.gripper_t, want.gripper_t);
    EXPECT_TRUE(got.sample.master_T_m.isApprox(want.master_T_m, 1e-12));
  }
  ASSERT_EQ(recording->journal.size(), journal.size());
  for (std::size_t i = 0; i < journal.size(); ++i) {
    EXPECT_EQ(lapsurgie::recording::journal_line(recording->journal[i]), lapsurgie::recording::journal_line(journal[i]));
  }
  ASSERT_EQ(recording->video_frames.size(), 1u);
  const RecordedVideoFrame& f = recording->video_frames[0];
  EXPECT_EQ(f.wall_ns, frame.wall_ns);
  EXPECT_EQ(f.file, frame.file);
  EXPECT_EQ(f.source_sequence, frame.source_sequence);
  EXPECT_EQ(f.pts_ns, frame.pts_ns);
  EXPECT_EQ(f.first_packet_wall_ns, frame.first_packet_wall_ns);
  EXPECT_EQ(f.stamp_valid, frame.stamp_valid);
  EXPECT_EQ(f.stamp_capture_ns, frame.stamp_capture_ns);
  EXPECT_EQ(f.stamp_frame_index, frame.stamp_frame_index);
  EXPECT_EQ(f.eye_width, frame.eye_width);
  EXPECT_EQ(f.eye_height, frame.eye_height);

  // The master's own topics, written by the recorder from what the loop received.
  const auto poses = messages_of(tmp.path() / "bag", "/MTML/measured_cp");
  ASSERT_EQ(poses.size(), 20u);
  for (std::size_t j = 0; j < poses.size(); ++j) {
    const teleop::MasterSample& want = sent[2 * j].second;
    geometry_msgs::msg::PoseStamped msg;
    ASSERT_TRUE(from_cdr<geometry_msgs::msg::PoseStampedPubSubType>(poses[j].data, msg));
    EXPECT_EQ(poses[j].timestamp_ns, want.receive_wall_ns);
    EXPECT_EQ(dds::to_nanoseconds(msg.header().stamp()), want.stamp_ns);
    EXPECT_EQ(msg.header().frame_id(), "MTML");
    EXPECT_EQ(msg.pose().position().x(), want.master_T_m.translation().x());
    EXPECT_EQ(msg.pose().position().z(), want.master_T_m.translation().z());
    // The bytes are what the type's serialize gives for that message.
    EXPECT_EQ(poses[j].data, to_cdr<geometry_msgs::msg::PoseStampedPubSubType>(msg));
  }
  const auto grippers = messages_of(tmp.path() / "bag", "/MTMR/gripper/measured_js");
  std::size_t valid_right = 0;
  for (std::size_t i = 1; i < sent.size(); i += 2) valid_right += sent[i].second.gripper_valid ? 1 : 0;
  ASSERT_EQ(grippers.size(), valid_right);
  sensor_msgs::msg::JointState js;
  ASSERT_TRUE(from_cdr<sensor_msgs::msg::JointStatePubSubType>(grippers[0].data, js));
  EXPECT_EQ(js.name(), std::vector<std::string>{"gripper"});
  ASSERT_EQ(js.position().size(), 1u);
  EXPECT_EQ(js.position()[0], sent[1].second.gripper);

  // DIR/journal.jsonl holds the same lines; DIR/recording.json sums it up.
  std::ifstream lines(tmp.path() / "bag" / "journal.jsonl");
  std::string line;
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    ASSERT_LT(n, journal.size());
    EXPECT_EQ(line, lapsurgie::recording::journal_line(journal[n]));
    ++n;
  }
  EXPECT_EQ(n, journal.size());
  std::ifstream manifest_file(tmp.path() / "bag" / "recording.json");
  const auto manifest = nlohmann::json::parse(manifest_file, nullptr, false);
  ASSERT_TRUE(manifest.is_object());
  EXPECT_EQ(manifest.at("version"), 1);
  EXPECT_EQ(manifest.at("stopped_reason"), "");
  EXPECT_EQ(manifest.at("program"), "lapsurgie-console");
  std::size_t valid_grippers = 0;
  for (const auto& [arm, sample] : sent) valid_grippers += sample.gripper_valid ? 1 : 0;
  // master_input, journal, video_frame, both masters' poses and their valid grippers.
  EXPECT_EQ(manifest.at("messages").get<std::uint64_t>(), 40u + 3u + 1u + 40u + valid_grippers);
  EXPECT_EQ(manifest.at("per_topic").at("/lapsurgie/console/master_input"), 40);
  EXPECT_EQ(manifest.at("video_files"), nlohmann::json::array({"video_0.mkv"}));
  EXPECT_FALSE(manifest.at("topics_not_recorded").empty());
}

TEST(SessionRecorderQueue, AFullQueueCountsDropsAndStopTwiceIsFine) {
  TempDir tmp;
  auto ring = make_ring();
  RecorderOptions options = options_for(tmp.path() / "bag", kNoDds);
  options.queue_capacity = 8;
  options.master_on_dds = true;  // only master_input is written per sample
  auto recorder = start_recorder(options, *ring);
  constexpr int kSent = 5000;
  for (int k = 0; k < kSent; ++k) recorder->on_master_input(Arm::left, static_cast<std::uint64_t>(k + 1), master_sample(k, Arm::left));
  recorder->stop();
  const RecorderStatus first = recorder->status();
  recorder->stop();
  const RecorderStatus second = recorder->status();
  EXPECT_GT(first.dropped, 0u);
  const std::uint64_t written = first.per_topic.at("/lapsurgie/console/master_input");
  EXPECT_EQ(written + first.dropped, static_cast<std::uint64_t>(kSent));
  EXPECT_EQ(first.per_topic.count("/MTML/measured_cp"), 0u);  // a DDS master's own topic: not synthesised
  EXPECT_EQ(second.messages, first.messages);
  EXPECT_EQ(second.dropped, first.dropped);
  auto recording = read_recording(tmp.path() / "bag");
  ASSERT_TRUE(recording) << recording.error().message;
  EXPECT_EQ(recording->master_inputs.size(), written);
  std::ifstream manifest_file(tmp.path() / "bag" / "recording.json");
  const auto manifest = nlohmann::json::parse(manifest_file, nullptr, false);
  ASSERT_TRUE(manifest.is_object());
  EXPECT_EQ(manifest.at("dropped").get<std::uint64_t>(), first.dropped);
  // After stop, feeds are ignored.
  recorder->on_master_input(Arm::left, kSent + 1, master_sample(0, Arm::left));
  EXPECT_EQ(recorder->status().messages, first.messages);
}

TEST(SessionRecorderDisk, AFullDiskStopsTheRecordingOnceWithTheReason) {
  TempDir tmp;
  struct statvfs fs {};
  ASSERT_EQ(::statvfs(tmp.path().c_str(), &fs), 0);
  const std::uint64_t free_now = static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize;
  auto ring = make_ring();
  RecorderOptions options = options_for(tmp.path() / "bag", kNoDds);
  options.min_free_bytes = free_now - 32 * 1024 * 1024;  // 32 MiB of room
  auto recorder = start_recorder(options, *ring);
  dds::testing::Locked<std::vector<std::string>> heard;
  recorder->set_on_stopped([&](const std::string& why) { heard.with([&](auto& all) { all.push_back(why); }); });
  JournalEntry big;
  big.kind = JournalKind::config;
  big.name = "config_in_use";
  big.message = std::string(64 * 1024, 'x');
  int fed = 0;
  const bool stopped = dds::testing::wait_until([&] {
    for (int i = 0; i < 16 && fed < 4096; ++i, ++fed) {  // up to 256 MiB
      big.wall_ns = 1'766'000'000'000'000'000 + fed;
      recorder->on_journal(big);
    }
    return !recorder->status().stopped_reason.empty();
  }, std::chrono::milliseconds(60000));
  ASSERT_TRUE(stopped) << "fed " << fed << " entries of 64 KiB";
  const RecorderStatus status = recorder->status();
  EXPECT_FALSE(status.recording);
  EXPECT_NE(status.stopped_reason.find("free"), std::string::npos) << status.stopped_reason;
  recorder->on_journal(big);  // ignored now
  recorder->stop();
  const auto calls = heard.get();
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0], status.stopped_reason);
  // What was committed before the stop opens.
  auto recording = read_recording(tmp.path() / "bag");
  ASSERT_TRUE(recording) << recording.error().message;
  EXPECT_GT(recording->journal.size(), 0u);
}

}  // namespace
}  // namespace lapsurgie::devices::recording
