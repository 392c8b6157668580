#include "qos.hpp"

#include <cmath>
#include <fastdds/rtps/common/Time_t.h>
#include <cstdint>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <memory>

namespace lapsurgie::devices::dds::qos {
namespace fdds = eprosima::fastdds::dds;

eprosima::fastrtps::Duration_t duration(double seconds) {
  if (!(seconds < 2.0e9)) return eprosima::fastrtps::c_TimeInfinite;  // beyond int32 seconds
  const double whole = std::floor(seconds);
  const auto nanosec = static_cast<std::uint32_t>(std::llround((seconds - whole) * 1e9));
  return {static_cast<std::int32_t>(whole), nanosec};
}

fdds::DomainParticipantQos participant(const DdsSettings& settings) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name("lapsurgie");
  if (settings.loopback_only) {
    // Tests and single-machine setups: nothing leaves this machine. UDP only
    // on 127.0.0.1, plus shared memory, which is also what discovery runs
    // on: "lo" has no MULTICAST flag, so SPDP multicast on UDP cannot work
    // there, and unicast discovery (initial peers 127.0.0.1) only probes the
    // ports of participant ids 0 … maxInitialPeersRange (4). Fast DDS 2.9
    // numbers participants per process from 1 and never reuses a number, so
    // a process that opens and closes its participant repeatedly (the test
    // binary) climbs out of that range and stops finding peers. Shared
    // memory's multicast emulation has no such limit; between two
    // participants on one host Fast DDS then also sends user data over
    // shared memory. A peer with UDP only (e.g. CycloneDDS) must list
    // 127.0.0.1 as a peer itself; it reaches us while our id is small.
    qos.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    qos.transport().user_transports.push_back(udp);
    qos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  }
  // Otherwise Fast DDS's builtin transports (shared memory + UDPv4) and
  // multicast discovery, exactly what ROS 2's rmw_fastrtps uses, so dVRK's
  // ROS 2 nodes and `ros2 topic echo` find us without configuration.
  return qos;
}

namespace {

fdds::DataWriterQos base_writer(int depth) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  // RELIABLE offered so both ROS 2 default (reliable) and sensor-data
  // (best-effort) readers match: RELIABILITY is request/offered and
  // reliable satisfies both. Our own readers are best effort, so no
  // acknowledgement traffic or retransmission of stale data to them.
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  // KEEP_LAST: write() replaces the oldest sample instead of blocking when
  // a reliable reader lags, so the loop thread never waits on the network.
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  // VOLATILE: a late joiner must not act on an old command or state.
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  // Unbounded strings and sequences (frame_id, JointState names): payloads
  // sized per sample instead of fastddsgen's default bounds.
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // XCDR1, as ROS 2 encodes (interfaces.md).
  qos.representation().m_value.clear();
  qos.representation().m_value.push_back(fdds::XCDR_DATA_REPRESENTATION);
  // Synchronous publication (default): sends from the caller's thread with
  // no extra queue; UDP/SHM sends do not wait for readers.
  qos.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  return qos;
}

}  // namespace

fdds::DataWriterQos stream_writer() {
  // Depth 1: a command is superseded by the next one 1-2 ms later.
  return base_writer(1);
}

fdds::DataWriterQos measured_writer() {
  fdds::DataWriterQos qos = base_writer(1);
  // Offered deadline: a reader that requests one (ours request none and
  // watch the samples themselves) matches only if offered ≤ requested.
  qos.deadline().period = duration(kMeasuredOfferedDeadline);
  return qos;
}

fdds::DataWriterQos state_writer() {
  // Small depth: state changes are events a reliable reader should not
  // lose when two come in quick succession (e.g. FAULT then DISABLED).
  return base_writer(kStateDepth);
}

fdds::DataReaderQos reader() {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  // BEST_EFFORT: matches reliable and best-effort writers (dVRK publishes
  // either way); a lost sample is superseded by the next one, never resent.
  qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  // KEEP_LAST 1: only the newest sample matters to a control loop.
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1;
  // VOLATILE: requests nothing from the past (matches any writer durability).
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  // No deadline here: DEADLINE is request/offered, and a finite requested
  // period refuses writers that offer none (dVRK's ROS 2 publishers).
  return qos;
}


fdds::DataReaderQos event_reader() {
  fdds::DataReaderQos qos = reader();
  // RELIABLE and deep: every press, release and tap is an event that
  // changes a level; none may be lost or overwritten by the next.
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.history().depth = kDvrkEventDepth;
  // TRANSIENT_LOCAL: a writer's kept events come in on match, oldest first,
  // so the levels are those of the newest. It matches only writers that are
  // TRANSIENT_LOCAL too, as dVRK's are (docs/dvrk.md).
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return qos;
}

}  // namespace lapsurgie::devices::dds::qos
