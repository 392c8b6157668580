#pragma once
// A simulated master for people without MTMs: the GUI's master pad moves
// each "hand" (set_pose, set_gripper, from the GUI thread) and the master
// streams the current hands at `stream_rate_hz`, like a real MTM, from its
// own thread. Samples are raw: the supervisor validates them like any other.

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <mutex>

#include "lapsurgie/devices/master_input.hpp"

namespace lapsurgie::devices {

/// The hands' current poses, shared by the pad (writer) and the master (reader).
class InteractiveHands {
 public:
  /// Each hand starts at `master_T_m` (the master base frame) with gripper 0.
  explicit InteractiveHands(const std::array<Eigen::Isometry3d, 2>& master_T_m);
  void set_pose(teleop::Arm arm, const Eigen::Isometry3d& master_T_m);
  void set_gripper(teleop::Arm arm, double gripper);  ///< rad
  [[nodiscard]] Eigen::Isometry3d pose(teleop::Arm arm) const;
  [[nodiscard]] double gripper(teleop::Arm arm) const;

 private:
  mutable std::mutex mutex_;
  std::array<Eigen::Isometry3d, 2> master_T_m_;
  std::array<double, 2> gripper_{0.0, 0.0};
};

struct InteractiveMasterOptions {
  double stream_rate_hz = 500.0;  ///< samples per second per arm, 10–10000
};

/// Streams `hands` until stopped. Refuses a stream rate outside 10–10000 Hz.
Expected<std::unique_ptr<MasterInput>> make_interactive_master(std::shared_ptr<const InteractiveHands> hands,
                                                                InteractiveMasterOptions options = {});

}  // namespace lapsurgie::devices
