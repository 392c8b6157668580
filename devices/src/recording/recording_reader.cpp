#include "lapsurgie/devices/recording/recording_reader.hpp"

#include <algorithm>
#include <map>

#include "dds/conversions.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "lapsurgie_msgs/msg/JournalEntryPubSubTypes.h"
#include "lapsurgie_msgs/msg/LoopTelemetryPubSubTypes.h"
#include "lapsurgie_msgs/msg/MasterInputPubSubTypes.h"
#include "lapsurgie_msgs/msg/TaskEventPubSubTypes.h"
#include "lapsurgie_msgs/msg/VideoFramePubSubTypes.h"
#include "message_codec.hpp"

namespace lapsurgie::devices::recording {
namespace {

using lapsurgie::recording::BagMessage;
using lapsurgie::recording::BagReader;

constexpr std::size_t kProblemsKept = 10;

/// What the reader makes of a topic; unknown topics are not read at all.
enum class Known { telemetry, master_input, journal, video_frame, task_event, servo_cp };

/// "/lapsurgie/left/servo_cp" → left: the arm is the segment before servo_cp.
std::optional<teleop::Arm> servo_arm(const std::string& name) {
  const std::string suffix = "/servo_cp";
  if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return std::nullopt;
  }
  const std::string head = name.substr(0, name.size() - suffix.size());
  const std::string arm = head.substr(head.rfind('/') + 1);
  if (arm == "left") return teleop::Arm::left;
  if (arm == "right") return teleop::Arm::right;
  return std::nullopt;
}

std::optional<Known> known(const lapsurgie::recording::BagTopic& topic) {
  if (topic.serialization_format != "cdr") return std::nullopt;
  if (topic.type == "lapsurgie_msgs/msg/LoopTelemetry") return Known::telemetry;
  if (topic.type == "lapsurgie_msgs/msg/MasterInput") return Known::master_input;
  if (topic.type == "lapsurgie_msgs/msg/JournalEntry") return Known::journal;
  if (topic.type == "lapsurgie_msgs/msg/VideoFrame") return Known::video_frame;
  if (topic.type == "lapsurgie_msgs/msg/TaskEvent") return Known::task_event;
  if (topic.type == "geometry_msgs/msg/PoseStamped" && servo_arm(topic.name)) return Known::servo_cp;
  return std::nullopt;
}

class Decoder {
 public:
  explicit Decoder(Recording& out) : out_(out) {}

  void decode(Known kind, const BagMessage& m) {
    switch (kind) {
      case Known::telemetry: {
        lapsurgie_msgs::msg::LoopTelemetry msg;
        if (!from_cdr<lapsurgie_msgs::msg::LoopTelemetryPubSubType>(m.data, msg)) return problem(m, "");
        out_.cycles.push_back(RecordedCycle{m.timestamp_ns, to_record(msg)});
        return;
      }
      case Known::master_input: {
        lapsurgie_msgs::msg::MasterInput msg;
        if (!from_cdr<lapsurgie_msgs::msg::MasterInputPubSubType>(m.data, msg)) return problem(m, "");
        auto input = to_master_input(msg);
        if (!input) return problem(m, input.error().message);
        out_.master_inputs.push_back(std::move(input).value());
        return;
      }
      case Known::journal: {
        lapsurgie_msgs::msg::JournalEntry msg;
        if (!from_cdr<lapsurgie_msgs::msg::JournalEntryPubSubType>(m.data, msg)) return problem(m, "");
        auto entry = to_journal_entry(msg);
        if (!entry) return problem(m, entry.error().message);
        out_.journal.push_back(std::move(entry).value());
        return;
      }
      case Known::video_frame: {
        lapsurgie_msgs::msg::VideoFrame msg;
        if (!from_cdr<lapsurgie_msgs::msg::VideoFramePubSubType>(m.data, msg)) return problem(m, "");
        out_.video_frames.push_back(to_video_frame(msg));
        return;
      }
      case Known::task_event: {
        lapsurgie_msgs::msg::TaskEvent msg;
        if (!from_cdr<lapsurgie_msgs::msg::TaskEventPubSubType>(m.data, msg)) return problem(m, "");
        RecordedTaskEvent e;
        e.wall_ns = m.timestamp_ns;
        e.kind = msg.kind();
        e.error_type = msg.error_type();
        e.arm = msg.arm();
        e.detail = msg.detail();
        e.ring = msg.ring();
        e.peg = msg.peg();
        out_.task_events.push_back(std::move(e));
        return;
      }
      case Known::servo_cp: {
        geometry_msgs::msg::PoseStamped msg;
        if (!from_cdr<geometry_msgs::msg::PoseStampedPubSubType>(m.data, msg)) return problem(m, "");
        RecordedCommand c;
        c.arm = *servo_arm(m.topic->name);
        c.wall_ns = m.timestamp_ns;
        c.stamp_ns = dds::to_nanoseconds(msg.header().stamp());
        const auto& p = msg.pose().position();
        const auto& q = msg.pose().orientation();
        c.position = Eigen::Vector3d(p.x(), p.y(), p.z());
        c.quaternion_xyzw = Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
        out_.commands.push_back(c);
        return;
      }
    }
  }

 private:
  void problem(const BagMessage& m, const std::string& why) {
    ++out_.undecodable;
    if (out_.problems.size() >= kProblemsKept) return;
    out_.problems.push_back(m.topic->name + " message at " + std::to_string(m.timestamp_ns) + " ns: " +
                            (why.empty() ? "does not decode as " + m.topic->type : why));
  }
  Recording& out_;
};

/// Per arm in index order, the two arms merged by receive time (loop clock).
void order_master_inputs(std::vector<RecordedMasterInput>& inputs) {
  std::array<std::vector<RecordedMasterInput>, 2> by_arm;
  for (auto& input : inputs) by_arm[teleop::index_of(input.arm)].push_back(std::move(input));
  for (auto& arm : by_arm) {
    std::stable_sort(arm.begin(), arm.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  }
  inputs.clear();
  std::merge(by_arm[0].begin(), by_arm[0].end(), by_arm[1].begin(), by_arm[1].end(), std::back_inserter(inputs),
             [](const auto& a, const auto& b) { return a.sample.t < b.sample.t; });
}

}  // namespace

Expected<Recording> read_recording(const std::filesystem::path& directory) {
  auto reader = BagReader::open(directory);
  if (!reader) return Error{"recording " + directory.string() + ": " + reader.error().message};
  Recording out;
  out.directory = directory;
  out.info = (*reader)->info();
  std::map<std::string, Known> topics;
  bool has_telemetry = false;
  for (const auto& topic : (*reader)->topics()) {
    if (const auto kind = known(topic)) {
      topics[topic.name] = *kind;
      has_telemetry = has_telemetry || *kind == Known::telemetry;
    }
  }
  if (!has_telemetry) {
    return Error{"recording " + directory.string() +
                 ": the bag has no telemetry topic (lapsurgie_msgs/msg/LoopTelemetry, /lapsurgie/console/telemetry)"};
  }
  std::vector<std::string> names;
  names.reserve(topics.size());
  for (const auto& [name, kind] : topics) names.push_back(name);
  Decoder decoder(out);
  auto read = (*reader)->for_each(names, [&](const BagMessage& m) {
    if (m.topic == nullptr) return true;
    if (auto it = topics.find(m.topic->name); it != topics.end()) decoder.decode(it->second, m);
    return true;
  });
  if (!read) return Error{"recording " + directory.string() + ": " + read.error().message};
  std::stable_sort(out.cycles.begin(), out.cycles.end(),
                   [](const RecordedCycle& a, const RecordedCycle& b) { return a.record.cycle < b.record.cycle; });
  order_master_inputs(out.master_inputs);
  return out;
}

}  // namespace lapsurgie::devices::recording
