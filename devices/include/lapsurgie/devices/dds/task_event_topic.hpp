#pragma once
// The simulated task's event topic (docs/robot-link.md, docs/study.md "Task
// events on DDS"): <prefix>/task/event, lapsurgie_msgs/TaskEvent, published
// by the patient side (lapsurgie-sim), read by the console's study view.
// RELIABLE, KEEP_LAST kTaskEventDepth on both ends, VOLATILE: an event is
// never superseded by the next, and a console that joins late starts its
// trial from the events it hears.

#include <string>

#include "lapsurgie/devices/dds/dds_settings.hpp"

namespace lapsurgie::devices::dds {

/// History of the writer and the reader: far more than a trial's events
/// in flight at once (a few per second).
inline constexpr int kTaskEventDepth = 256;

/// "/lapsurgie/task/event" for the default prefix.
std::string task_event_topic(const DdsSettings& settings);

}  // namespace lapsurgie::devices::dds
