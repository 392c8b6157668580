#pragma once
// Between the recorder's plain C++ records and the lapsurgie_msgs types of
// the bag (docs/recording.md "Topics and the recorder"), and between a
// generated message and its CDR bytes: exactly what the type's
// PubSubType::serialize puts on the wire (4-byte encapsulation header first).

#include <cstdint>
#include <cstring>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <span>
#include <string>
#include <vector>

#include "lapsurgie/devices/recording/recording_types.hpp"
#include "lapsurgie/recording/session_journal.hpp"
#include "lapsurgie/teleop/telemetry.hpp"
#include "lapsurgie_msgs/msg/JournalEntry.h"
#include "lapsurgie_msgs/msg/LoopTelemetry.h"
#include "lapsurgie_msgs/msg/MasterInput.h"
#include "lapsurgie_msgs/msg/VideoFrame.h"

namespace lapsurgie::devices::recording {

using Bytes = std::vector<std::uint8_t>;

/// The CDR of `msg` as PubSubType writes it, in a buffer of this thread
/// that the next call reuses (no allocation once it is large enough);
/// empty if it does not serialise.
template <typename PubSubType>
std::span<const std::uint8_t> cdr_view(const typename PubSubType::type& msg) {
  thread_local PubSubType type;
  thread_local eprosima::fastrtps::rtps::SerializedPayload_t payload;
  auto* data = const_cast<typename PubSubType::type*>(&msg);  // serialize() takes void*, reads only
  const std::uint32_t size = type.getSerializedSizeProvider(data)();
  if (payload.max_size < size) payload.reserve(size);
  payload.length = 0;
  if (!type.serialize(data, &payload)) return {};
  return {payload.data, payload.length};
}

/// The same as a vector of its own.
template <typename PubSubType>
Bytes to_cdr(const typename PubSubType::type& msg) {
  const auto view = cdr_view<PubSubType>(msg);
  return Bytes(view.begin(), view.end());
}

/// Decodes CDR bytes into `msg`; false when they are not a `PubSubType::type`.
template <typename PubSubType>
bool from_cdr(std::span<const std::uint8_t> bytes, typename PubSubType::type& msg) {
  if (bytes.size() < 4) return false;
  thread_local PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  try {
    return type.deserialize(&payload, &msg);
  } catch (...) {  // fastcdr throws on a short buffer or a boolean that is not 0/1
    return false;
  }
}

/// A record as /…/console/telemetry carries it, header stamped `wall_ns`.
lapsurgie_msgs::msg::LoopTelemetry to_message(const teleop::TelemetryRecord& record, std::int64_t wall_ns);
/// The inverse, field by field (padding zeroed, so equal records compare equal bytewise).
teleop::TelemetryRecord to_record(const lapsurgie_msgs::msg::LoopTelemetry& msg);

/// One master sample as /…/console/master_input carries it.
lapsurgie_msgs::msg::MasterInput to_message(teleop::Arm arm, std::uint64_t index, const teleop::MasterSample& sample,
                                            const std::string& master_name);
/// The inverse; an error names the field that is not valid (arm).
Expected<RecordedMasterInput> to_master_input(const lapsurgie_msgs::msg::MasterInput& msg);

lapsurgie_msgs::msg::JournalEntry to_message(const lapsurgie::recording::JournalEntry& entry);
Expected<lapsurgie::recording::JournalEntry> to_journal_entry(const lapsurgie_msgs::msg::JournalEntry& msg);

lapsurgie_msgs::msg::VideoFrame to_message(const RecordedVideoFrame& frame);
RecordedVideoFrame to_video_frame(const lapsurgie_msgs::msg::VideoFrame& msg);

}  // namespace lapsurgie::devices::recording
