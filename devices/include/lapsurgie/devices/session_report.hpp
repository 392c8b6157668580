#pragma once
// What a teleoperation session did, for the headless console's --report
// (JSON) and the GUI's link panel: cycles, commands, deadlines, lateness and
// end-to-end latency percentiles, states visited, tracking error, events.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lapsurgie/devices/dds/robot_link.hpp"
#include "lapsurgie/teleop/fixed_rate_loop.hpp"
#include "lapsurgie/teleop/latency_histogram.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::devices {

/// Per-arm observations of the loop thread (no allocation per cycle); the
/// end-to-end latency is the publisher thread's.
struct ArmObservations {
  std::uint64_t published = 0;        ///< cycles with a command out
  std::uint64_t fresh = 0;            ///< of which this cycle's solution
  std::uint64_t limited = 0;          ///< inverse mapping limited
  std::uint64_t speed_clamped = 0;
  std::array<std::uint64_t, 5> cycles_in_state{};  ///< by teleop::ArmState
  std::array<double, 5> first_time_in_state{-1, -1, -1, -1, -1};  ///< s since start, −1 never
  /// Master stamp → the publisher thread's write() (system clock), for the
  /// first command of each master sample that went out.
  teleop::LatencyHistogram end_to_end;
  std::int64_t last_master_stamp_ns = 0;
  double tracking_position_max = 0.0;  ///< m
  double tracking_position_sum = 0.0;
  std::uint64_t tracking_samples = 0;
  double tracking_orientation_max = 0.0;  ///< rad
  double max_theta = 0.0;                 ///< rad, largest |θ1|, |θ2| published
};

struct LoopObservations {
  double started = 0.0;  ///< loop clock, first cycle
  std::array<ArmObservations, 2> arms;
};

/// The hand-over of each cycle's commands from the loop thread to the
/// publisher thread (the only one that calls DDS write()). After stop():
/// offered = published + overwritten.
struct CommandHandoffStatistics {
  std::uint64_t offered = 0;         ///< frames the loop offered (one per cycle)
  std::uint64_t published = 0;       ///< frames the publisher thread wrote
  std::uint64_t overwritten = 0;     ///< replaced by a newer frame before it was taken (skipped)
  std::uint64_t console_states = 0;  ///< console states written
  bool realtime = false;             ///< the publisher thread got SCHED_FIFO
};

struct SessionReport {
  double loop_rate = 0.0;
  bool realtime = false;
  bool aligned_to_master = false;
  std::string master;
  int dds_domain = 0;
  teleop::LoopStatistics loop;
  LoopObservations observations;
  dds::RobotLinkStatistics link;
  CommandHandoffStatistics publisher;
  std::uint64_t master_samples = 0;
  std::uint64_t deadline_missed = 0;
  std::array<double, 2> measured_jaw{0.0, 0.0};  ///< rad, the robot's latest jaw/measured_js
  std::vector<std::string> rejected;
  std::vector<teleop::Event> events;
};

/// The report as JSON text (SI units; latencies in s).
std::string to_json(const SessionReport& report);

}  // namespace lapsurgie::devices
