#pragma once
// The exact inverse of kinematics.md: the shaft through port and tip, then an
// X-Y-Z Euler decomposition of the tip orientation in a shaft frame.

#include <Eigen/Geometry>
#include <array>

#include "lapsurgie/kinematics/instrument_profile.hpp"

namespace lapsurgie::kinematics::detail {

/// Geometry fixed by the tip target and the port, whatever θ1 and θ2 are.
struct ShaftGeometry {
  Eigen::Matrix3d base_R_s0;  ///< a frame whose x axis is the shaft direction s
  Eigen::Vector3d base_p_h2;  ///< x_tt* − l1 s
  double l0 = 0.0;            ///< l1 − |x_tt* − x_rcm|
};

/// One exact solution: S0ᵀ R_tt* = Rx(ψ) Ry(−k θ1) Rz(−k θ2).
struct ExactAngles {
  double psi = 0.0;
  double theta1 = 0.0;
  double theta2 = 0.0;
};

/// A chain by its shaft frame (x axis s through the port), the depth of the
/// tip past the port and the passive angles: the coordinates the inverse
/// works in. x_tt = x_rcm + depth · s.
struct ShaftState {
  Eigen::Matrix3d base_R_shaft;
  double depth = 0.0;
  double theta1 = 0.0;
  double theta2 = 0.0;
};

ShaftGeometry shaft_geometry(const InstrumentProfile& profile, const Eigen::Vector3d& base_p_tt,
                             const Eigen::Vector3d& base_p_rcm);

/// Whether s0_R_tt is at the X-Y-Z gimbal edge (|k θ1| = 90°), where ψ and θ2 couple.
bool at_gimbal_edge(const Eigen::Matrix3d& s0_R_tt);

/// The principal solution (|k θ1| ≤ 90°, |k θ2| ≤ 180°). At the gimbal edge
/// (|k θ1| = 90°) only ψ − k θ2 sign-combinations are defined: θ2 is then
/// `preferred_theta2` and ψ absorbs the rest, which is exact all the same.
ExactAngles principal_angles(const InstrumentProfile& profile, const Eigen::Matrix3d& s0_R_tt,
                             double preferred_theta2);

/// The other Euler branch of a principal solution (ψ+π, π−kθ1, kθ2+π):
/// both reproduce the target; outside the limits either may be the better start.
ExactAngles other_branch(const InstrumentProfile& profile, const ExactAngles& principal);

/// base_T_h1 for given angles: R_h1 = S0 Rx(ψ) Ry(−θ1) Rz(−θ2),
/// x_h1 = x_h2 + l12 · S0 Rx(ψ) Ry(−θ1) e_x.
Eigen::Isometry3d handle_pose(const InstrumentProfile& profile, const ShaftGeometry& shaft,
                              const ExactAngles& angles);

/// The shaft frame, depth and angles of a chain of given angles: S0 Rx(ψ), l1 − l0.
ShaftState shaft_state(const InstrumentProfile& profile, const ShaftGeometry& shaft,
                       const ExactAngles& angles);

/// base_T_h1 of a chain: x_h2 = x_rcm − (l1 − depth) s, R_h1 = R_shaft Ry(−θ1) Rz(−θ2),
/// x_h1 = x_h2 + l12 · R_shaft Ry(−θ1) e_x.
Eigen::Isometry3d handle_pose(const InstrumentProfile& profile, const Eigen::Vector3d& base_p_rcm,
                              const ShaftState& state);

}  // namespace lapsurgie::kinematics::detail
