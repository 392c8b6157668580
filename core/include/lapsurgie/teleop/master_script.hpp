#pragma once
// One line of a master script: the `lapsurgie-replay` input format of
// interfaces.md, shared by the replay (offline, loop time) and the scripted
// master of the console (real time). Only the form is checked here; a pose
// that is well formed but not finite or not unit is kept raw, because it is
// still a master sample the supervisor must see and reject.

#include <Eigen/Geometry>
#include <optional>
#include <string_view>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::teleop {

struct MasterScriptLine {
  double t = 0.0;  ///< s
  std::optional<Arm> arm;
  /// A master pose sample, as written (may be non-finite or non-unit: NaN
  /// matrix entries where the numbers were not usable).
  std::optional<Eigen::Isometry3d> pose;
  std::optional<double> gripper;  ///< rad
  std::optional<bool> clutch;
  std::optional<bool> operator_present;
  std::optional<bool> camera;
  std::optional<bool> robot_link;
  std::optional<bool> engage;
  std::optional<bool> acknowledge;
};

/// Parses one line; the error names the key and the rule. Every field is
/// validated before any is returned, so a bad line changes nothing.
Expected<MasterScriptLine> parse_master_script_line(std::string_view line);

}  // namespace lapsurgie::teleop
