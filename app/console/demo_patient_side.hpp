#pragma once
// The demo's patient side (lapsurgie-console --demo): lapsurgie-sim on the
// demo's private domain and, with --robot g1, lapsurgie-sim as a Unitree G1
// on a second private domain with lapsurgie-g1-bridge between the two
// (docs/g1.md), all on this machine only.

#include <optional>
#include <string>
#include <vector>

#include "child_program.hpp"
#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::app {

class DemoPatientSide {
 public:
  DemoPatientSide();
  ~DemoPatientSide() { stop(); }
  DemoPatientSide(const DemoPatientSide&) = delete;
  DemoPatientSide& operator=(const DemoPatientSide&) = delete;

  /// Starts the simulator (its video and calibration-camera `simulator_arguments`)
  /// and, with `g1`, the bridge; the robot's domain is demo_robot_domain(console_domain).
  /// `bridge_arguments` are added to the bridge's (its --security).
  Expected<bool> start(int console_domain, bool g1, const std::vector<std::string>& simulator_arguments,
                       const std::vector<std::string>& bridge_arguments = {});
  /// The bridge first (it releases the arms over its ramp), then the simulator.
  void stop();
  /// How a started program ended, if one did.
  [[nodiscard]] std::optional<std::string> ended();
  [[nodiscard]] std::string describe() const;

 private:
  ChildProgram simulator_;
  ChildProgram bridge_;
  bool g1_ = false;
};

/// The demo G1's DDS domain beside the console's demo domain.
int demo_robot_domain(int console_domain);

}  // namespace lapsurgie::app
