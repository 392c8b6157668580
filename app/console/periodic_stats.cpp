#include "periodic_stats.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>

namespace lapsurgie::app {
namespace {

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The nearest-rank percentile of sorted values (0 when empty).
double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

}  // namespace

PeriodicStats::PeriodicStats(double period_s, const devices::TeleopSession& session,
                             std::function<nlohmann::json()> video)
    : period_s_(period_s), session_(session), video_(std::move(video)), started_s_(steady_s()),
      next_s_(started_s_ + period_s) {
  cursor_ = session.telemetry().written();  // the first period starts now
}

nlohmann::json PeriodicStats::loop_json(const std::vector<teleop::TelemetryRecord>& records, std::uint64_t lost,
                                        std::uint64_t missed_before) {
  std::vector<double> lateness;
  lateness.reserve(records.size());
  double compute_max = 0.0;
  std::uint64_t events = 0;
  std::array<std::uint64_t, 2> published{0, 0};
  for (const teleop::TelemetryRecord& record : records) {
    lateness.push_back(record.lateness);
    compute_max = std::max(compute_max, record.compute);
    events += record.events;
    for (std::size_t i = 0; i < 2; ++i) published[i] += record.arms[i].published ? 1 : 0;
  }
  std::sort(lateness.begin(), lateness.end());
  nlohmann::json loop = {{"records", records.size()},
                         {"records_lost", lost},
                         {"lateness_p50_s", percentile(lateness, 50.0)},
                         {"lateness_p99_s", percentile(lateness, 99.0)},
                         {"lateness_max_s", lateness.empty() ? 0.0 : lateness.back()},
                         {"compute_max_s", compute_max},
                         {"events", events},
                         {"published", {{"left", published[0]}, {"right", published[1]}}}};
  if (!records.empty()) {
    const teleop::TelemetryRecord& last = records.back();
    loop["cycles"] = last.cycle + 1;
    loop["missed_deadlines"] = last.missed_deadlines;  // since the loop started
    loop["missed_in_period"] = last.missed_deadlines - missed_before;
    loop["any_fault_latched"] = last.any_fault_latched;
    loop["states"] = {{"left", std::string(teleop::to_string(last.arms[0].state))},
                      {"right", std::string(teleop::to_string(last.arms[1].state))}};
  }
  return loop;
}

void PeriodicStats::poll(std::ostream& out) {
  incoming_.clear();
  lost_ += session_.telemetry().read_since(cursor_, incoming_);
  records_.insert(records_.end(), incoming_.begin(), incoming_.end());
  const double now = steady_s();
  if (now < next_s_) return;
  nlohmann::json line = {{"line", lines_++}, {"t_s", now - started_s_}, {"period_s", period_s_}};
  line["loop"] = loop_json(records_, lost_, missed_before_);
  if (!records_.empty()) missed_before_ = records_.back().missed_deadlines;
  const devices::dds::RobotLinkStatistics link = session_.link_statistics();
  line["dds"] = {{"servo_published", link.servo_published},
                 {"measured_received", link.measured_received},
                 {"measured_rejected", link.measured_rejected},
                 {"deadline_missed", link.deadline_missed},
                 {"operating_state_received", link.operating_state_received},
                 {"joints_received", link.joints_received},
                 {"matched_command_readers", link.matched_command_readers},
                 {"matched_measured_writers", link.matched_measured_writers}};
  if (video_) {
    const nlohmann::json video = video_();
    line["video"] = {{"received", video["received"]},
                     {"presented", video["presented"]},
                     {"dropped", video["dropped"]},
                     {"fps_last_second", video["fps_last_second"]},
                     {"source_counters", video["source_counters"]}};
  }
  out << "lapsurgie-console: stats " << line.dump() << std::endl;  // flushed: a reader follows it live
  records_.clear();
  lost_ = 0;
  while (next_s_ <= now) next_s_ += period_s_;
}

}  // namespace lapsurgie::app
