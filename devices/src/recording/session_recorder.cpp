#include "lapsurgie/devices/recording/session_recorder.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <nlohmann/json.hpp>
#include <pthread.h>
#include <thread>
#include <variant>

#include "dds/conversions.hpp"
#include "dds_taps.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie/build_info.hpp"
#include "lapsurgie/io/atomic_file.hpp"
#include "lapsurgie_msgs/msg/JournalEntryPubSubTypes.h"
#include "lapsurgie_msgs/msg/LoopTelemetryPubSubTypes.h"
#include "lapsurgie_msgs/msg/MasterInputPubSubTypes.h"
#include "lapsurgie_msgs/msg/VideoFramePubSubTypes.h"
#include "message_codec.hpp"
#include "record_queue.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace lapsurgie::devices::recording {
namespace {

using lapsurgie::recording::BagTopic;
using lapsurgie::recording::BagWriter;
using lapsurgie::recording::offered_qos_yaml;
using Clock = std::chrono::steady_clock;

constexpr auto kCommitInterval = std::chrono::milliseconds(200);
constexpr auto kPollInterval = std::chrono::milliseconds(20);  // ≤ 50 ms between ring reads

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// The console's own topics, by their index in the topic table.
enum OwnTopic : std::size_t { kTelemetry, kMasterInput, kJournal, kVideoFrame, kMasterPose0, kMasterGripper0 = 6,
                              kOwnTopics = 8 };

struct CdrItem {
  std::size_t topic = 0;
  std::int64_t wall_ns = 0;
  Bytes cdr;
};
struct MasterItem {
  teleop::Arm arm = teleop::Arm::left;
  std::uint64_t index = 0;
  teleop::MasterSample sample;
};
using Item = std::variant<CdrItem, MasterItem, lapsurgie::recording::JournalEntry, RecordedVideoFrame>;

struct TopicSlot {
  BagTopic topic;
  int bag_id = -1;  ///< -1: not in the bag (a synthesised master topic with a DDS master)
};

}  // namespace

struct SessionRecorder::Impl {
  Impl(RecorderOptions o, const teleop::TeleopLoopThread::Telemetry& ring)
      : options(std::move(o)), telemetry(ring), queue(options.queue_capacity) {}

  RecorderOptions options;
  const teleop::TeleopLoopThread::Telemetry& telemetry;
  std::unique_ptr<BagWriter> bag;
  std::unique_ptr<DdsTaps> taps;
  std::vector<TopicSlot> slots;
  BoundedQueue<Item> queue;
  std::atomic<bool> accepting{true};
  std::FILE* journal_file = nullptr;
  std::int64_t started_wall_ns = 0;
  std::vector<std::string> video_files;  ///< writer thread only until joined

  std::mutex status_mutex;  ///< guards status, on_stopped
  RecorderStatus status;
  std::function<void(const std::string&)> on_stopped;

  std::mutex wake_mutex;
  std::condition_variable wake;
  bool stop_requested = false;  ///< under wake_mutex
  std::thread writer;
  std::mutex stop_mutex;
  bool stopped = false;  ///< under stop_mutex

  // ---- writer thread ----------------------------------------------------------
  std::uint64_t telemetry_cursor = 0;
  std::uint64_t telemetry_lost = 0;
  std::uint64_t messages = 0, bytes = 0;
  std::vector<std::uint64_t> counts;
  bool failed = false;

  std::int64_t loop_wall(double t) const { return options.loop_to_wall ? options.loop_to_wall(t) : wall_now_ns(); }

  void write(std::size_t topic, std::int64_t wall_ns, std::span<const std::uint8_t> cdr) {
    if (failed || topic >= slots.size() || slots[topic].bag_id < 0 || cdr.empty()) return;
    auto written = bag->write(slots[topic].bag_id, wall_ns, cdr);
    if (!written) {
      fail(bag->stopped().empty() ? written.error().message : bag->stopped());
      return;
    }
    ++messages;
    bytes += cdr.size();
    ++counts[topic];
  }

  void fail(const std::string& why) {
    failed = true;
    accepting.store(false);
    std::function<void(const std::string&)> callback;
    {
      const std::lock_guard lock(status_mutex);
      status.stopped_reason = why;
      status.recording = false;
      callback = on_stopped;
    }
    if (callback) callback(why);
  }

  void write_master(const MasterItem& m) {
    const std::size_t i = teleop::index_of(m.arm);
    const std::string& master = options.dds.master_names[i];
    const std::int64_t wall = m.sample.receive_wall_ns != 0 ? m.sample.receive_wall_ns : loop_wall(m.sample.t);
    write(kMasterInput, wall, cdr_view<lapsurgie_msgs::msg::MasterInputPubSubType>(to_message(m.arm, m.index, m.sample, master)));
    if (options.master_on_dds) return;
    // No master on DDS: the master's own topics from what the loop received.
    const auto stamp = dds::to_time_ns(m.sample.stamp_ns);
    write(kMasterPose0 + i, wall,
          cdr_view<geometry_msgs::msg::PoseStampedPubSubType>(dds::to_pose_stamped(m.sample.master_T_m, stamp, master)));
    if (m.sample.gripper_valid) {
      auto joints = dds::to_joint_state(stamp, {"gripper"}, {m.sample.gripper});
      joints.header().frame_id(master);
      write(kMasterGripper0 + i, wall, cdr_view<sensor_msgs::msg::JointStatePubSubType>(joints));
    }
  }

  void write_journal(const lapsurgie::recording::JournalEntry& entry) {
    const std::int64_t wall = entry.wall_ns != 0 ? entry.wall_ns : wall_now_ns();
    write(kJournal, wall, cdr_view<lapsurgie_msgs::msg::JournalEntryPubSubType>(to_message(entry)));
    if (journal_file != nullptr) {
      const std::string line = lapsurgie::recording::journal_line(entry) + "\n";
      std::fwrite(line.data(), 1, line.size(), journal_file);
    }
  }

  void write_video(const RecordedVideoFrame& frame) {
    write(kVideoFrame, frame.wall_ns, cdr_view<lapsurgie_msgs::msg::VideoFramePubSubType>(to_message(frame)));
    if (!frame.file.empty() && (video_files.empty() || video_files.back() != frame.file)) {
      if (std::find(video_files.begin(), video_files.end(), frame.file) == video_files.end()) {
        video_files.push_back(frame.file);
      }
      const std::lock_guard lock(status_mutex);
      status.video_file = frame.file;
    }
  }

  void drain(std::vector<teleop::TelemetryRecord>& records, std::vector<Item>& items) {
    records.clear();
    telemetry_lost += telemetry.read_since(telemetry_cursor, records);
    for (const teleop::TelemetryRecord& r : records) {
      const std::int64_t wall = loop_wall(r.t);
      write(kTelemetry, wall, cdr_view<lapsurgie_msgs::msg::LoopTelemetryPubSubType>(to_message(r, wall)));
    }
    queue.take(items);
    for (const Item& item : items) {
      if (const auto* cdr = std::get_if<CdrItem>(&item)) {
        write(cdr->topic, cdr->wall_ns, cdr->cdr);
      } else if (const auto* master = std::get_if<MasterItem>(&item)) {
        write_master(*master);
      } else if (const auto* journal = std::get_if<lapsurgie::recording::JournalEntry>(&item)) {
        write_journal(*journal);
      } else {
        write_video(std::get<RecordedVideoFrame>(item));
      }
    }
  }

  void commit() {
    if (failed) return;
    if (journal_file != nullptr) std::fflush(journal_file);
    if (auto committed = bag->commit(); !committed) {
      fail(bag->stopped().empty() ? committed.error().message : bag->stopped());
    }
  }

  void publish_status() {
    const std::lock_guard lock(status_mutex);
    status.messages = messages;
    status.bytes = bytes;
    status.dropped = queue.dropped() + telemetry_lost;
    for (std::size_t i = 0; i < slots.size(); ++i) {
      if (slots[i].bag_id >= 0) status.per_topic[slots[i].topic.name] = counts[i];
    }
    status.writer_cpu_seconds = thread_cpu_seconds();
  }

  void run() {
    pthread_setname_np(pthread_self(), "lapsurgie-rec");  // seen in top, perf, gdb
    std::vector<teleop::TelemetryRecord> records;
    records.reserve(4096);
    std::vector<Item> items;
    auto last_commit = Clock::now();
    for (;;) {
      bool stopping = false;
      {
        std::unique_lock lock(wake_mutex);
        wake.wait_for(lock, kPollInterval, [this] { return stop_requested; });
        stopping = stop_requested;
      }
      if (!failed) drain(records, items);
      if (stopping || Clock::now() - last_commit >= kCommitInterval) {
        commit();
        last_commit = Clock::now();
      }
      publish_status();
      if (stopping || failed) break;
    }
    (void)bag->close();
    publish_status();
  }
};

SessionRecorder::SessionRecorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SessionRecorder::~SessionRecorder() { stop(); }

Expected<std::unique_ptr<SessionRecorder>> SessionRecorder::start(
    RecorderOptions options, const teleop::TeleopLoopThread::Telemetry& telemetry) {
  if (options.queue_capacity == 0) return Error{"recorder: queue_capacity must be at least 1"};
  auto impl = std::make_unique<Impl>(std::move(options), telemetry);
  Impl& r = *impl;
  lapsurgie::recording::BagWriterOptions bag_options;
  bag_options.directory = r.options.directory;
  bag_options.max_file_bytes = r.options.max_file_bytes;
  bag_options.min_free_bytes = r.options.min_free_bytes;
  auto bag = BagWriter::open(bag_options);
  if (!bag) return bag.error();
  r.bag = std::move(bag).value();
  r.started_wall_ns = wall_now_ns();

  // The console's own topics (never on DDS): under the topic prefix.
  const std::string own = r.options.dds.topic_prefix + "/console/";
  const std::string own_qos = offered_qos_yaml(true, 10);
  const dds::TopicNames names = dds::topic_names(r.options.dds);
  r.slots.resize(kOwnTopics);
  r.slots[kTelemetry].topic = {own + "telemetry", "lapsurgie_msgs/msg/LoopTelemetry", "cdr", own_qos};
  r.slots[kMasterInput].topic = {own + "master_input", "lapsurgie_msgs/msg/MasterInput", "cdr", own_qos};
  r.slots[kJournal].topic = {own + "journal", "lapsurgie_msgs/msg/JournalEntry", "cdr", own_qos};
  r.slots[kVideoFrame].topic = {own + "video_frame", "lapsurgie_msgs/msg/VideoFrame", "cdr", own_qos};
  for (std::size_t i = 0; i < 2; ++i) {
    r.slots[kMasterPose0 + i].topic = {names.master_measured_cp[i], "geometry_msgs/msg/PoseStamped", "cdr",
                                       offered_qos_yaml(true, 1)};
    r.slots[kMasterGripper0 + i].topic = {names.master_gripper[i], "sensor_msgs/msg/JointState", "cdr",
                                          offered_qos_yaml(true, 1)};
  }
  const std::size_t registered_own = r.options.master_on_dds ? kMasterPose0 : kOwnTopics;
  for (std::size_t i = 0; i < registered_own; ++i) {
    auto id = r.bag->add_topic(r.slots[i].topic);
    if (!id) return id.error();
    r.slots[i].bag_id = *id;
  }

  // The DDS topics: samples may arrive before they are registered below;
  // they wait in the queue, which the writer thread only reads once started.
  Impl* self = impl.get();
  r.taps = DdsTaps::open(r.options.dds, r.options.master_on_dds, kOwnTopics,
                         [self](std::size_t index, std::int64_t wall_ns, Bytes&& cdr) {
                           if (!self->accepting.load(std::memory_order_relaxed)) return;
                           self->queue.push(CdrItem{index, wall_ns, std::move(cdr)});
                         });
  for (const TappedTopic& tapped : r.taps->topics()) {
    if (r.slots.size() <= tapped.index) r.slots.resize(tapped.index + 1);
    r.slots[tapped.index].topic = tapped.topic;
    auto id = r.bag->add_topic(tapped.topic);
    if (!id) {
      r.taps->close();
      return id.error();
    }
    r.slots[tapped.index].bag_id = *id;
  }
  r.counts.assign(r.slots.size(), 0);
  if (auto committed = r.bag->commit(); !committed) {
    r.taps->close();
    return committed.error();
  }

  const auto journal_path = r.options.directory / "journal.jsonl";
  r.journal_file = std::fopen(journal_path.c_str(), "ae");
  if (r.journal_file == nullptr) {
    r.taps->close();
    return Error{"recorder: cannot open " + journal_path.string() + " for appending"};
  }
  {
    const std::lock_guard lock(r.status_mutex);
    r.status.recording = true;
    r.status.directory = r.options.directory;
    r.status.topics_not_recorded = r.taps->not_recorded();
  }
  r.telemetry_cursor = telemetry.written();
  r.writer = std::thread([self] { self->run(); });
  return std::unique_ptr<SessionRecorder>(new SessionRecorder(std::move(impl)));
}

void SessionRecorder::on_master_input(teleop::Arm arm, std::uint64_t index, const teleop::MasterSample& sample) {
  if (!impl_->accepting.load(std::memory_order_relaxed)) return;
  impl_->queue.push(MasterItem{arm, index, sample});
}

void SessionRecorder::on_journal(const lapsurgie::recording::JournalEntry& entry) {
  if (!impl_->accepting.load(std::memory_order_relaxed)) return;
  impl_->queue.push(entry);
}

void SessionRecorder::on_video_frame(const RecordedVideoFrame& frame) {
  if (!impl_->accepting.load(std::memory_order_relaxed)) return;
  impl_->queue.push(frame);
}

void SessionRecorder::set_on_stopped(std::function<void(const std::string& why)> on_stopped) {
  const std::lock_guard lock(impl_->status_mutex);
  impl_->on_stopped = std::move(on_stopped);
}

void SessionRecorder::stop() {
  Impl& r = *impl_;
  const std::lock_guard once(r.stop_mutex);
  if (r.stopped) return;
  r.stopped = true;
  // No DDS sample, then no feed, after this; the writer drains what is queued.
  r.taps->close();
  r.accepting.store(false);
  {
    const std::lock_guard lock(r.wake_mutex);
    r.stop_requested = true;
  }
  r.wake.notify_all();
  if (r.writer.joinable()) r.writer.join();
  if (r.journal_file != nullptr) {
    std::fclose(r.journal_file);
    r.journal_file = nullptr;
  }
  RecorderStatus final_status;
  {
    const std::lock_guard lock(r.status_mutex);
    r.status.recording = false;
    final_status = r.status;
  }
  nlohmann::json per_topic = nlohmann::json::object();
  for (const auto& [name, count] : final_status.per_topic) per_topic[name] = count;
  const nlohmann::json manifest{
      {"version", 1},
      {"started_wall_ns", r.started_wall_ns},
      {"stopped_wall_ns", wall_now_ns()},
      {"stopped_reason", final_status.stopped_reason},
      {"messages", final_status.messages},
      {"dropped", final_status.dropped},
      {"per_topic", per_topic},
      {"topics_not_recorded", final_status.topics_not_recorded},
      {"video_files", r.video_files},
      {"program", "lapsurgie-console"},
      {"build", describe(core_build_info())},
  };
  // Best effort: the bag is complete without it (a full disk may refuse it).
  (void)io::write_file_atomically(r.options.directory / "recording.json", manifest.dump(2) + "\n");
}

RecorderStatus SessionRecorder::status() const {
  const std::lock_guard lock(impl_->status_mutex);
  return impl_->status;
}

}  // namespace lapsurgie::devices::recording
