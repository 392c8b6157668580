#pragma once
// What one simulated arm did over a run, for the simulator's report:
// commands received and refused (with the first refusal messages), servo_cp
// latency (reception wall time − header stamp), how far the wrist trailed
// its last command, and the range of the passive angles. Fixed size after
// construction apart from the few kept messages: safe to update every cycle.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "lapsurgie/teleop/latency_histogram.hpp"

namespace lapsurgie::sim {

/// min/max of a quantity seen over the run (empty: no sample yet).
struct Range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void add(double value) {
    if (value < min) min = value;
    if (value > max) max = value;
  }
  [[nodiscard]] bool empty() const { return min > max; }
};

/// Mean and maximum of a non-negative error.
struct ErrorSummary {
  std::uint64_t count = 0;
  double sum = 0.0;
  double max = 0.0;
  void add(double value) {
    ++count;
    sum += value;
    if (value > max) max = value;
  }
  [[nodiscard]] double mean() const { return count == 0 ? 0.0 : sum / static_cast<double>(count); }
};

struct ArmStatistics {
  /// How many refusal messages are kept verbatim (the rest are counted).
  static constexpr std::size_t kKeptRefusals = 8;

  std::uint64_t commands_received = 0;   ///< servo_cp, valid or not
  std::uint64_t commands_refused = 0;
  std::uint64_t jaw_received = 0;
  std::uint64_t jaw_refused = 0;
  std::vector<std::string> first_refusals;  ///< servo_cp and jaw, in order, at most kKeptRefusals
  std::uint64_t hold_episodes = 0;          ///< command timeouts
  std::uint64_t blocked_steps = 0;          ///< steps refused: the chain would be invalid
  std::uint64_t blocked_episodes = 0;
  std::uint64_t beyond_limit_steps = 0;     ///< steps with |θ1| or |θ2| > θmax (chain still valid)
  std::uint64_t stale_stamps = 0;           ///< servo_cp whose stamp was after its reception

  /// s, commands with a known stamp newer than the one before (a
  /// re-published hold carries its old stamp and would count its age).
  teleop::LatencyHistogram servo_latency;
  double last_stamp = 0.0;                  ///< newest servo_cp stamp seen
  /// Distance of the first command after a hold (or the start) from where
  /// the wrist stands: a console that jumps the robot shows here.
  double max_resume_offset = 0.0;           ///< m
  /// The first resumes (a command while holding), to tell them apart.
  struct Resume {
    double t = 0.0;       ///< s, reception time on the simulator's clock
    double offset = 0.0;  ///< m, from where the wrist stood
  };
  static constexpr std::size_t kKeptResumes = 8;
  std::vector<Resume> first_resumes;        ///< at most kKeptResumes
  /// Largest distance of any valid command from the wrist (lag included).
  double max_command_offset = 0.0;          ///< m
  ErrorSummary tracking_position;           ///< |p_ee − p_cmd|, m, while following
  ErrorSummary tracking_rotation;           ///< angle(R_ee, R_cmd), rad, while following
  Range theta1;                             ///< rad
  Range theta2;                             ///< rad
  Range insertion;                          ///< m

  /// Counts a refusal and keeps its message if there is room; returns
  /// whether it is worth telling a person now (the first kKeptRefusals, then
  /// every 1000th, so a misbehaving console does not flood the log).
  bool note_refusal(const std::string& message);
};

}  // namespace lapsurgie::sim
