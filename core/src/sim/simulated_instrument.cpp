#include "lapsurgie/sim/simulated_instrument.hpp"

#include <stdexcept>
#include <string>

#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::sim {

SimulatedInstrument::SimulatedInstrument(kinematics::InstrumentProfile profile,
                                         const Eigen::Vector3d& base_p_rcm)
    : profile_(std::move(profile)), base_p_rcm_(base_p_rcm) {
  if (auto violation = kinematics::find_profile_violation(profile_)) {
    throw std::invalid_argument("SimulatedInstrument: bad instrument profile: " + *violation);
  }
  if (!base_p_rcm_.allFinite()) throw std::invalid_argument("SimulatedInstrument: port not finite");
}

Expected<InstrumentPose> SimulatedInstrument::at(const Eigen::Isometry3d& base_T_ee) const {
  const Eigen::Isometry3d base_T_h1 = kinematics::handle_from_ee(profile_, base_T_ee);
  const kinematics::ForwardResult chain = kinematics::forward_map(profile_, base_T_h1, base_p_rcm_);
  if (!chain.ok()) {
    return Error{std::string(kinematics::to_string(chain.status)) + ": " + chain.error};
  }
  InstrumentPose out;
  out.base_T_ee = base_T_ee;
  out.base_T_h1 = base_T_h1;
  out.base_T_tt = chain.base_T_tt;
  out.base_T_shaft.linear() =
      base_T_h1.linear() * math::rot_z(chain.theta2) * math::rot_y(chain.theta1);
  out.base_T_shaft.translation() = chain.base_p_h2;
  out.theta1 = chain.theta1;
  out.theta2 = chain.theta2;
  out.insertion = chain.insertion;
  out.within_limits = chain.within_limits;
  return out;
}

}  // namespace lapsurgie::sim
