#pragma once
// `lapsurgie-replay` (interfaces.md): a recorded master stream, as JSON Lines
// of timed events, fed through TeleopCycle — exactly the console's code —
// with the robot modelled as "measured = last command". The loop runs at the
// configured rate between the events, so staleness and timeouts behave as in
// real time; every cycle writes one line per arm.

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

class ReplaySession {
 public:
  /// `write_line` receives each output line, without newline.
  ReplaySession(const teleop::TeleopConfig& config, std::function<void(const std::string&)> write_line);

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

  teleop::TeleopCycle cycle_;
  std::function<void(const std::string&)> write_line_;
  double period_;
  std::optional<double> next_cycle_t_;
  teleop::Pedals pedals_;
  std::array<ArmInputs, 2> arms_;
  std::size_t lines_ = 0;
  std::size_t cycles_ = 0;
};

}  // namespace lapsurgie::tools
