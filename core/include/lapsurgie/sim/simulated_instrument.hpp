#pragma once
// One wristed instrument held by a robot wrist and passing through its port:
// where its tip is for a wrist pose, computed with the same forward map the
// console inverts (kinematics.md), so the simulated tip is a consequence of
// the wrist motion, not an assumption. A wrist pose for which the chain is
// not valid (port on the handle axis, handle 2 cannot reach the shaft, tip
// before the port) is physically impossible: the answer says why.

#include <Eigen/Geometry>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"

namespace lapsurgie::sim {

/// The whole instrument for one wrist pose (base frame, SI).
struct InstrumentPose {
  Eigen::Isometry3d base_T_ee = Eigen::Isometry3d::Identity();  ///< robot wrist
  Eigen::Isometry3d base_T_h1 = Eigen::Isometry3d::Identity();  ///< handle 1
  Eigen::Isometry3d base_T_tt = Eigen::Isometry3d::Identity();  ///< tool tip
  /// Shaft frame R_shaft = R_h1 Rz(θ2) Ry(θ1) at handle 2: its x axis runs
  /// along the shaft through the port to the tip (l1 from handle 2).
  Eigen::Isometry3d base_T_shaft = Eigen::Isometry3d::Identity();
  double theta1 = 0.0;     ///< rad
  double theta2 = 0.0;     ///< rad
  double insertion = 0.0;  ///< |x_tt − x_rcm|, m
  bool within_limits = false;  ///< |θ1|, |θ2| ≤ θmax
};

class SimulatedInstrument {
 public:
  /// Throws std::invalid_argument for a profile find_profile_violation refuses
  /// or a non-finite port.
  SimulatedInstrument(kinematics::InstrumentProfile profile, const Eigen::Vector3d& base_p_rcm);

  /// The instrument with the wrist at `base_T_ee`, or why that is impossible
  /// ("unreachable: …", "invalid: …", the forward map's status and reason).
  [[nodiscard]] Expected<InstrumentPose> at(const Eigen::Isometry3d& base_T_ee) const;

  [[nodiscard]] const kinematics::InstrumentProfile& profile() const { return profile_; }
  [[nodiscard]] const Eigen::Vector3d& port() const { return base_p_rcm_; }

 private:
  kinematics::InstrumentProfile profile_;
  Eigen::Vector3d base_p_rcm_;
};

}  // namespace lapsurgie::sim
