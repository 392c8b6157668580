#pragma once
// `--stats-every SECONDS` (headless): one JSON line on stdout per period with
// the loop's lateness and missed deadlines over that period, the robot link's
// DDS counters and the video's, so that a long run (bench/soak.py) can be
// followed while it runs. Only the owner's thread works here: it drains the
// loop's telemetry ring (every cycle's record) and reads atomic counters; the
// loop itself is not touched.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <vector>

#include "lapsurgie/devices/teleop_session.hpp"

namespace lapsurgie::app {

class PeriodicStats {
 public:
  /// `video` (may be empty) gives the video's report (VideoMonitor::report).
  PeriodicStats(double period_s, const devices::TeleopSession& session, std::function<nlohmann::json()> video);

  /// Owner's thread, at least every few seconds (the ring holds 4096
  /// cycles): takes the new records; writes a line once a period has passed.
  void poll(std::ostream& out);

  /// One period's figures from its records (pure: the line's "loop" part).
  /// `missed_before`: the loop's missed deadlines before the period.
  static nlohmann::json loop_json(const std::vector<teleop::TelemetryRecord>& records, std::uint64_t lost,
                                  std::uint64_t missed_before);

 private:
  double period_s_;
  const devices::TeleopSession& session_;
  std::function<nlohmann::json()> video_;
  std::uint64_t cursor_ = 0;
  std::uint64_t lost_ = 0;
  std::uint64_t missed_before_ = 0;
  std::vector<teleop::TelemetryRecord> records_;
  std::vector<teleop::TelemetryRecord> incoming_;
  double started_s_;
  double next_s_;
  std::uint64_t lines_ = 0;
};

}  // namespace lapsurgie::app
