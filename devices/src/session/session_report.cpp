#include "lapsurgie/devices/session_report.hpp"

#include <algorithm>
#include <numeric>
#include <nlohmann/json.hpp>

namespace lapsurgie::devices {
namespace {

using nlohmann::ordered_json;
using teleop::ArmState;

constexpr std::size_t kEventsListed = 1000;  // a long run's report stays readable

ordered_json percentiles(const teleop::LatencyHistogram& histogram) {
  ordered_json out;
  out["count"] = histogram.count();
  out["p50"] = histogram.quantile(0.50);
  out["p99"] = histogram.quantile(0.99);
  out["p99_9"] = histogram.quantile(0.999);  // the loop's lateness budget is set on it (bench/README.md)
  out["max"] = histogram.max();
  return out;
}

ordered_json arm_json(const ArmObservations& arm) {
  ordered_json out;
  out["published_commands"] = arm.published;
  out["fresh_commands"] = arm.fresh;
  out["limited_solutions"] = arm.limited;
  out["speed_clamped_cycles"] = arm.speed_clamped;
  // States in the order they were first visited.
  std::array<std::size_t, 5> order{0, 1, 2, 3, 4};
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double ta = arm.first_time_in_state[a], tb = arm.first_time_in_state[b];
    if ((ta < 0.0) != (tb < 0.0)) return tb < 0.0;
    return ta < tb;
  });
  ordered_json visited = ordered_json::array();
  ordered_json cycles = ordered_json::object();
  for (std::size_t s : order) {
    if (arm.first_time_in_state[s] < 0.0) continue;
    const std::string name(teleop::to_string(static_cast<ArmState>(s)));
    visited.push_back(name);
    cycles[name] = arm.cycles_in_state[s];
  }
  out["states_visited"] = visited;
  out["cycles_in_state"] = cycles;
  out["end_to_end_latency_s"] = percentiles(arm.end_to_end);
  ordered_json tracking;
  tracking["samples"] = arm.tracking_samples;
  tracking["position_mean_m"] =
      arm.tracking_samples ? arm.tracking_position_sum / static_cast<double>(arm.tracking_samples) : 0.0;
  tracking["position_max_m"] = arm.tracking_position_max;
  tracking["orientation_max_rad"] = arm.tracking_orientation_max;
  out["tracking_error"] = tracking;
  out["max_abs_theta_rad"] = arm.max_theta;
  return out;
}

}  // namespace

std::string to_json(const SessionReport& report) {
  ordered_json out;
  ordered_json loop;
  loop["rate_hz"] = report.loop_rate;
  loop["realtime"] = report.realtime;
  loop["aligned_to_master"] = report.aligned_to_master;
  loop["cycles"] = report.loop.cycles;
  loop["missed_deadlines"] = report.loop.missed_deadlines;
  loop["lateness_s"] = percentiles(report.loop.lateness);
  loop["compute_s"] = percentiles(report.loop.compute);
  out["loop"] = loop;
  out["master"] = report.master;
  out["master_samples"] = report.master_samples;

  ordered_json dds;
  dds["domain"] = report.dds_domain;
  dds["servo_published"] = report.link.servo_published;
  dds["measured_received"] = report.link.measured_received;
  dds["measured_rejected"] = report.link.measured_rejected;
  dds["measured_while_unheard"] = report.link.measured_while_unheard;
  dds["deadline_missed"] = report.deadline_missed;
  dds["operating_state_received"] = report.link.operating_state_received;
  dds["joint_states_received"] = report.link.joints_received;
  dds["joint_states_rejected"] = report.link.joints_rejected;
  dds["matched_command_readers"] = report.link.matched_command_readers;
  dds["matched_measured_writers"] = report.link.matched_measured_writers;
  dds["rejected"] = report.rejected;
  ordered_json publisher;
  publisher["realtime"] = report.publisher.realtime;
  publisher["frames_offered"] = report.publisher.offered;
  publisher["frames_published"] = report.publisher.published;
  publisher["frames_overwritten"] = report.publisher.overwritten;
  publisher["console_states_published"] = report.publisher.console_states;
  dds["publisher"] = publisher;
  out["dds"] = dds;

  ordered_json arms;
  arms["left"] = arm_json(report.observations.arms[0]);
  arms["right"] = arm_json(report.observations.arms[1]);
  arms["left"]["measured_jaw_rad"] = report.measured_jaw[0];
  arms["right"]["measured_jaw_rad"] = report.measured_jaw[1];
  out["arms"] = arms;

  ordered_json events = ordered_json::array();
  for (std::size_t i = 0; i < std::min(report.events.size(), kEventsListed); ++i) {
    const teleop::Event& event = report.events[i];
    ordered_json e;
    e["t"] = event.t - report.observations.started;
    e["arm"] = event.arm ? ordered_json(std::string(teleop::to_string(*event.arm))) : ordered_json(nullptr);
    e["name"] = event.name;
    e["message"] = event.message;
    e["latches"] = event.latches;
    events.push_back(e);
  }
  out["events_total"] = report.events.size();
  out["events"] = events;
  // replace: peer text is sanitised where it enters (devices/src/dds); this is the last line of defence.
  return out.dump(2, ' ', false, ordered_json::error_handler_t::replace);
}

}  // namespace lapsurgie::devices
