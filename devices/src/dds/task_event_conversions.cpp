#include "task_event_conversions.hpp"

#include <array>
#include <cmath>

#include "conversions.hpp"
#include "lapsurgie/common/sanitize_text.hpp"
#include "lapsurgie/devices/dds/task_event_topic.hpp"
#include "lapsurgie/study/study_types.hpp"

namespace lapsurgie::devices::dds {
namespace {

constexpr std::array kKinds{sim::TaskEventKind::touch,   sim::TaskEventKind::grasp,
                            sim::TaskEventKind::release, sim::TaskEventKind::placed,
                            sim::TaskEventKind::dropped, sim::TaskEventKind::handoff,
                            sim::TaskEventKind::error};

template <typename Values>
std::string one_of(const Values& values) {
  std::string out;
  for (const auto& v : values) {
    if (!out.empty()) out += " | ";
    out += std::string(key(v));
  }
  return out;
}

// Peer text as it may be quoted in a message: safe, and short.
std::string quoted(const std::string& text) { return "'" + sanitize_peer_text(text, 64) + "'"; }

}  // namespace

std::string task_event_topic(const DdsSettings& settings) { return settings.topic_prefix + "/task/event"; }

lapsurgie_msgs::msg::TaskEvent to_task_event_message(const sim::TaskEvent& event, double wall_stamp) {
  lapsurgie_msgs::msg::TaskEvent msg;
  msg.header().stamp(to_time(wall_stamp));
  msg.t(event.t);
  msg.kind(std::string(key(event.kind)));
  msg.error_type(event.error ? std::string(study::key(*event.error)) : std::string());
  msg.arm(event.arm ? std::string(teleop::to_string(*event.arm)) : std::string());
  msg.ring(event.ring);
  msg.peg(event.peg);
  msg.detail(sanitize_peer_text(event.detail));
  return msg;
}

Expected<sim::TaskEvent> to_task_event(const lapsurgie_msgs::msg::TaskEvent& msg) {
  sim::TaskEvent event;
  if (!std::isfinite(msg.t())) return Error{"t must be a finite time in s on the simulator clock"};
  event.t = msg.t();
  const auto kind = sim::parse_task_event_kind(msg.kind());
  if (!kind) return Error{"kind " + quoted(msg.kind()) + " is not one of " + one_of(kKinds)};
  event.kind = *kind;
  if (event.kind == sim::TaskEventKind::error) {
    event.error = study::parse_error_type(msg.error_type());
    if (!event.error) {
      return Error{"error_type " + quoted(msg.error_type()) + " of an error is not one of " +
                   one_of(study::kErrorTypes)};
    }
  } else if (!msg.error_type().empty()) {
    return Error{"error_type " + quoted(msg.error_type()) + " must be empty unless kind is error (kind " +
                 msg.kind() + ")"};
  }
  if (!msg.arm().empty()) {
    event.arm = teleop::arm_from_string(msg.arm());
    if (!event.arm) return Error{"arm " + quoted(msg.arm()) + " is not one of left | right | \"\""};
  }
  if (msg.ring() < -1) return Error{"ring " + std::to_string(msg.ring()) + " must be an index ≥ 0 or -1 (none)"};
  if (msg.peg() < -1) return Error{"peg " + std::to_string(msg.peg()) + " must be an index ≥ 0 or -1 (none)"};
  event.ring = msg.ring();
  event.peg = msg.peg();
  event.detail = sanitize_peer_text(msg.detail());
  return event;
}

}  // namespace lapsurgie::devices::dds
