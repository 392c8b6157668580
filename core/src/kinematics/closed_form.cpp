#include "closed_form.hpp"

#include <cmath>

#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::kinematics::detail {
namespace {

// cos(kθ1) below which the X-Y-Z decomposition is treated as gimbal-locked.
constexpr double kGimbalLockCosine = 1e-9;

// Any frame with x = s: y from the base axis least aligned with s.
Eigen::Matrix3d frame_with_x_axis(const Eigen::Vector3d& s) {
  Eigen::Index least_aligned = 0;
  s.cwiseAbs().minCoeff(&least_aligned);
  const Eigen::Vector3d reference = Eigen::Vector3d::Unit(least_aligned);
  const Eigen::Vector3d y = reference.cross(s).normalized();
  Eigen::Matrix3d frame;
  frame.col(0) = s;
  frame.col(1) = y;
  frame.col(2) = s.cross(y);
  return frame;
}

}  // namespace

ShaftGeometry shaft_geometry(const InstrumentProfile& profile, const Eigen::Vector3d& base_p_tt,
                             const Eigen::Vector3d& base_p_rcm) {
  const Eigen::Vector3d rcm_to_tip = base_p_tt - base_p_rcm;
  const double depth = rcm_to_tip.norm();
  const Eigen::Vector3d s = rcm_to_tip / depth;
  ShaftGeometry shaft;
  shaft.base_R_s0 = frame_with_x_axis(s);
  shaft.base_p_h2 = base_p_tt - profile.l1 * s;
  shaft.l0 = profile.l1 - depth;
  return shaft;
}

// cos b of m = Rx(a) Ry(b) Rz(c), from the first row (entries ≤ 1: no hypot needed).
double cos_pitch(const Eigen::Matrix3d& m) { return std::sqrt(m(0, 0) * m(0, 0) + m(0, 1) * m(0, 1)); }

bool at_gimbal_edge(const Eigen::Matrix3d& m) { return cos_pitch(m) <= kGimbalLockCosine; }

ExactAngles principal_angles(const InstrumentProfile& profile, const Eigen::Matrix3d& m,
                             double preferred_theta2) {
  // m = Rx(a) Ry(b) Rz(c): m(0,2) = sin b, m(0,0) = cos b cos c, m(0,1) = −cos b sin c.
  const double cos_b = cos_pitch(m);
  const double b = std::atan2(m(0, 2), cos_b);
  const double c = cos_b <= kGimbalLockCosine ? -profile.k * preferred_theta2
                                     : std::atan2(-m(0, 1), m(0, 0));
  // ψ from what is left once b and c are taken out, so that the three angles
  // always reproduce m, including near the gimbal edge.
  const Eigen::Matrix3d rx = m * math::rot_z(-c) * math::rot_y(-b);
  const double a = std::atan2(rx(2, 1), rx(1, 1));
  return ExactAngles{a, -b / profile.k, -c / profile.k};
}

ExactAngles other_branch(const InstrumentProfile& profile, const ExactAngles& principal) {
  const double b = -profile.k * principal.theta1;
  const double c = -profile.k * principal.theta2;
  const ExactAngles other{math::wrap_angle(principal.psi + M_PI),
                          -math::wrap_angle(M_PI - b) / profile.k,
                          -math::wrap_angle(c + M_PI) / profile.k};
  return other;
}

ShaftState shaft_state(const InstrumentProfile& profile, const ShaftGeometry& shaft,
                       const ExactAngles& angles) {
  return ShaftState{shaft.base_R_s0 * math::rot_x(angles.psi), profile.l1 - shaft.l0,
                    angles.theta1, angles.theta2};
}

Eigen::Isometry3d handle_pose(const InstrumentProfile& profile, const Eigen::Vector3d& base_p_rcm,
                              const ShaftState& state) {
  const Eigen::Vector3d s = state.base_R_shaft.col(0);
  const Eigen::Matrix3d base_R_v = state.base_R_shaft * math::rot_y(-state.theta1);
  Eigen::Isometry3d base_T_h1 = Eigen::Isometry3d::Identity();
  base_T_h1.linear() = base_R_v * math::rot_z(-state.theta2);
  base_T_h1.translation() =
      base_p_rcm - (profile.l1 - state.depth) * s + profile.l12 * base_R_v.col(0);
  return base_T_h1;
}

Eigen::Isometry3d handle_pose(const InstrumentProfile& profile, const ShaftGeometry& shaft,
                              const ExactAngles& angles) {
  // x_rcm = x_h2 + l0 s.
  const ShaftState state = shaft_state(profile, shaft, angles);
  return handle_pose(profile, shaft.base_p_h2 + shaft.l0 * state.base_R_shaft.col(0), state);
}

}  // namespace lapsurgie::kinematics::detail
