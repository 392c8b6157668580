#pragma once
// Commands as the patient side receives them (interfaces.md: servo_cp and
// jaw/servo_jp per arm), before validation, and the validation itself. The
// DDS layer passes messages on unvalidated; the simulator decides here.

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "lapsurgie/common/expected.hpp"

namespace lapsurgie::sim {

/// One servo_cp (target robot wrist pose base_T_ee*), as received.
struct ServoCpCommand {
  double t = 0.0;              ///< s, reception time on the simulator's clock
  double stamp = 0.0;          ///< header stamp, s since the epoch (0: unknown)
  double received_wall = 0.0;  ///< wall clock at reception, s since the epoch (0: unknown)
  std::string frame_id;
  Eigen::Vector3d base_p_ee = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector4d q_xyzw{0.0, 0.0, 0.0, 1.0};           ///< as sent, not normalised
};

/// One jaw/servo_jp, as received.
struct JawCommand {
  double t = 0.0;      ///< s, reception time on the simulator's clock
  double stamp = 0.0;  ///< header stamp, s since the epoch
  double jaw = 0.0;    ///< rad, as sent
};

/// The commanded wrist pose, or why it is refused: frame_id not
/// `base_frame` (the robot's base frame, DdsSettings::base_frame; the message
/// names both: servo_cp in frame "base", not "pelvis"), non-finite position
/// or quaternion, quaternion not unit within 1e-6.
Expected<Eigen::Isometry3d> validate_servo_cp(const ServoCpCommand& command, const std::string& base_frame);

/// Rounding a jaw opening may carry across a wire format and still be taken
/// (then clamped into [0, jaw_max]); far below any physical meaning.
inline constexpr double kJawTolerance = 1e-9;  // rad

/// Why a jaw opening is refused (not finite, outside [0, jaw_max] by more
/// than kJawTolerance), or nothing.
std::optional<std::string> jaw_problem(double jaw, double jaw_max);

}  // namespace lapsurgie::sim
