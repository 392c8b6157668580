#pragma once
// The QoS of every DDS entity the devices create, in one place (interfaces.md).
// Why each choice is what it is lives in qos.cpp next to the setting.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "lapsurgie/devices/dds/dds_settings.hpp"

namespace lapsurgie::devices::dds::qos {

/// s: the Deadline the patient side's measured-state writers offer. It
/// publishes at 500 Hz (2 ms); DEADLINE is request/offered (offered ≤
/// requested to match), so this must not exceed any reader's request. The
/// console's readers request none (their watchdog is its own) and
/// validate() refuses a measured_deadline below it.
inline constexpr double kMeasuredOfferedDeadline = 0.010;

/// History depth of the event-like writers (operating_state, console state).
inline constexpr int kStateDepth = 10;

/// Participant: one per domain per process (participant.cpp).
eprosima::fastdds::dds::DomainParticipantQos participant(const DdsSettings& settings);

/// Streams (servo_cp, jaw, setpoints): the latest value is all that matters.
eprosima::fastdds::dds::DataWriterQos stream_writer();
/// Measured state of the patient side: a stream writer offering a deadline.
eprosima::fastdds::dds::DataWriterQos measured_writer();
/// Low-rate states (operating_state, console state).
eprosima::fastdds::dds::DataWriterQos state_writer();

/// Every reader: best effort, latest sample only; no deadline requested.
eprosima::fastdds::dds::DataReaderQos reader();
/// dVRK's console events (the pedals): RELIABLE, TRANSIENT_LOCAL, KEEP_LAST
/// kDvrkEventDepth, as cisst-ros publishes them "latched", so that the
/// console learns the pedal states that existed before it started.
eprosima::fastdds::dds::DataReaderQos event_reader();
/// The history dVRK keeps of its console events.
inline constexpr int kDvrkEventDepth = 100;

/// Seconds as a DDS duration.
eprosima::fastrtps::Duration_t duration(double seconds);

}  // namespace lapsurgie::devices::dds::qos
