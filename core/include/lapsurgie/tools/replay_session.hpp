#pragma once
// `lapsurgie-replay` (interfaces.md): a recorded master stream, as JSON Lines
// of timed events, fed through TeleopCycle — exactly the console's code —
// with the robot modelled as "measured = last command". The loop runs at the
// configured rate between the events, so staleness and timeouts behave as in
// real time; every cycle writes one line per arm.
//
// Times are checked before any cycle runs, so that a bad recording answers
// "invalid" lines instead of stepping billions of cycles: t finite, within
// [0, kMaxReplayTime], not earlier than the previous accepted line and at
// most kMaxReplayGap after it.

#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "lapsurgie/teleop/config.hpp"
#include "lapsurgie/teleop/master_script.hpp"
#include "lapsurgie/teleop/teleop_cycle.hpp"

namespace lapsurgie::tools {

/// s: the latest time a line may carry (11.6 days; times are from the
/// start of the recording, and the loop's 1e-3 s steps stay exact to 1e-9).
inline constexpr double kMaxReplayTime = 1e6;
/// s: the longest gap between consecutive lines the replay steps through
/// (30 000 cycles at 500 Hz); a longer pause is a separate recording.
inline constexpr double kMaxReplayGap = 60.0;

class ReplaySession {
 public:
  /// `write_line` receives each output line, without newline. `max_gap` (s)
  /// is the longest gap stepped through; a fuzzer passes less, to try inputs
  /// rather than cycles.
  ReplaySession(const teleop::TeleopConfig& config, std::function<void(const std::string&)> write_line,
                double max_gap = kMaxReplayGap);

  /// Handles one input line: runs the cycles due before its time, then applies
  /// it. A line that cannot be parsed or validated yields an "invalid" line.
  void feed(std::string_view line);

  /// Runs the cycle that applies the last events. Call once at the end.
  void finish();

  [[nodiscard]] std::size_t cycles() const { return cycles_; }

 private:
  struct ArmInputs {
    std::optional<Eigen::Isometry3d> master_T_m;
    double gripper = 0.0;
    bool robot_link = true;
  };

  void run_cycles_before(double t);
  void run_cycle();
  void write_cycle(const teleop::CycleResult& result);
  void apply(const teleop::MasterScriptLine& line);
  [[nodiscard]] std::string time_problem(double t) const;

  teleop::TeleopCycle cycle_;
  std::function<void(const std::string&)> write_line_;
  double period_;
  double max_gap_;
  std::optional<double> next_cycle_t_;
  std::optional<double> last_line_t_;  ///< t of the last accepted line
  teleop::Pedals pedals_;
  std::array<ArmInputs, 2> arms_;
  std::size_t lines_ = 0;
  std::size_t cycles_ = 0;
};

}  // namespace lapsurgie::tools
