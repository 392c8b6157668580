#pragma once
// Forward map of the instrument: where the tip is for a given handle pose.

#include <Eigen/Geometry>
#include <string>

#include "lapsurgie/kinematics/chain.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/kinematics/status.hpp"

namespace lapsurgie::kinematics {

struct ForwardResult {
  Status status = Status::invalid;   ///< ok, unreachable or invalid
  StatusText error;                  ///< why, when not ok
  Eigen::Isometry3d base_T_tt = Eigen::Isometry3d::Identity();
  Eigen::Vector3d base_p_h2 = Eigen::Vector3d::Zero();
  double theta1 = 0.0;               ///< rad
  double theta2 = 0.0;               ///< rad
  double l0 = 0.0;                   ///< |x_rcm − x_h2|, m
  double insertion = 0.0;            ///< l1 − l0 = |x_tt − x_rcm|, m
  bool within_limits = false;        ///< |θ1|, |θ2| ≤ θmax

  [[nodiscard]] bool ok() const { return status == Status::ok; }
};

/// F(P_h1, x_rcm). Never throws; the chain must satisfy l0 cos θ1 > l12 and l1 > l0.
ForwardResult forward_map(const InstrumentProfile& profile, const Eigen::Isometry3d& base_T_h1,
                          const Eigen::Vector3d& base_p_rcm) noexcept;

/// P_ee = P_h1 · Trans(t_offset) and its inverse.
Eigen::Isometry3d ee_from_handle(const InstrumentProfile& profile,
                                 const Eigen::Isometry3d& base_T_h1);
Eigen::Isometry3d handle_from_ee(const InstrumentProfile& profile,
                                 const Eigen::Isometry3d& base_T_ee);

/// The chain constants of a profile.
ChainGeometry chain_geometry(const InstrumentProfile& profile);

}  // namespace lapsurgie::kinematics
