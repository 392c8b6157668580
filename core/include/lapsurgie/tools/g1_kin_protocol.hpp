#pragma once
// The JSON Lines protocol of `lapsurgie-kin g1 fk|ik` (README "Tools"): the
// Unitree G1's arm kinematics (docs/g1.md "Kinematics") for external checks
// and the benchmark. One output line per input line; SI units (m, rad, s),
// poses {"p":[x,y,z],"q":[x,y,z,w]} in the pelvis frame; an input "id" is
// echoed; a bad line yields "status":"invalid" with an "error".
//
//   fk  in  {"arm":"left|right", "q":[7], "waist":[3]?}
//       out {"status":"ok", "wrist":POSE, "within_limits":bool}
//           (within_limits: q inside the URDF limits)
//   ik  in  {"arm", "target":POSE, "seed":[7]?, "waist":[3]?, "dt":s?}
//       out {"status":"ok|limited|unreachable", "q":[7], "pos_err":m, "rot_err":rad,
//            "iterations":n, "speed_limited":bool, "solve_ns":n (when timed)}
//   waist: yaw, roll, pitch, default 0. seed: q_last of G1ArmIk::solve, default
//   the posture (0). dt: the cycle, default infinity (no speed limit: the
//   answer is the solver's unscaled solution).

#include <array>
#include <string>
#include <string_view>

#include "lapsurgie/robot/g1_arm_ik.hpp"
#include "lapsurgie/robot/g1_arm_model.hpp"

namespace lapsurgie::tools {

enum class G1KinMode { forward, inverse };

class G1KinLineProcessor {
 public:
  /// `time_solves` adds "solve_ns", the wall time of the IK solve alone.
  /// Throws std::invalid_argument for options G1ArmIk refuses.
  G1KinLineProcessor(G1KinMode mode, const robot::G1Model& model, bool time_solves,
                     const robot::IkOptions& options = {});

  /// The output line (without newline) for one input line. Never throws.
  [[nodiscard]] std::string process(std::string_view line) const noexcept;

 private:
  [[nodiscard]] std::string forward(std::string_view line) const;
  [[nodiscard]] std::string inverse(std::string_view line) const;

  G1KinMode mode_;
  std::array<robot::G1ArmIk, 2> iks_;  ///< by teleop::index_of(arm); each holds its chain
  bool time_solves_;
};

}  // namespace lapsurgie::tools
