#pragma once
// Between sim::TaskEvent and lapsurgie_msgs/TaskEvent (task_event_topic.hpp).

#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/sim/task_events.hpp"
#include "lapsurgie_msgs/msg/TaskEvent.h"

namespace lapsurgie::devices::dds {

/// The message of an event, header stamped `wall_stamp` (s since the epoch);
/// the detail sanitised and cut to kPeerTextMaxBytes.
lapsurgie_msgs::msg::TaskEvent to_task_event_message(const sim::TaskEvent& event, double wall_stamp);

/// The event a received message carries, or why it is refused (the field
/// and the rule: "kind 'poke' is not one of touch | grasp | …"). Text is
/// sanitised before it is quoted or kept.
Expected<sim::TaskEvent> to_task_event(const lapsurgie_msgs::msg::TaskEvent& msg);

}  // namespace lapsurgie::devices::dds
