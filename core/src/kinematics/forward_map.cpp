#include "lapsurgie/kinematics/forward_map.hpp"

#include <cmath>

#include "forward_chain.hpp"
#include "lapsurgie/kinematics/chain.hpp"
#include "lapsurgie/math/validation.hpp"

namespace lapsurgie::kinematics {
namespace {

// Below this |q| (m) the port is on the handle-1 axis and v is undefined.
constexpr double kMinPerpendicularDistance = 1e-12;

ForwardResult failure(Status status, const StatusText& message) {
  ForwardResult result;
  result.status = status;
  result.error = message;
  return result;
}

}  // namespace

ChainGeometry chain_geometry(const InstrumentProfile& profile) {
  return ChainGeometry{profile.l12, profile.l1, profile.k};
}

Eigen::Isometry3d ee_from_handle(const InstrumentProfile& profile,
                                 const Eigen::Isometry3d& base_T_h1) {
  return base_T_h1 * Eigen::Translation3d(profile.t_offset);
}

Eigen::Isometry3d handle_from_ee(const InstrumentProfile& profile,
                                 const Eigen::Isometry3d& base_T_ee) {
  return base_T_ee * Eigen::Translation3d(-profile.t_offset);
}

ForwardResult forward_map(const InstrumentProfile& profile, const Eigen::Isometry3d& base_T_h1,
                          const Eigen::Vector3d& base_p_rcm) noexcept {
  if (auto violation = find_profile_violation(profile)) {
    return failure(Status::invalid, StatusText("bad instrument profile: ").append(*violation));
  }
  if (!math::is_valid_transform(base_T_h1, 1e-6)) {
    return failure(Status::invalid, "handle pose is not a finite rigid transform");
  }
  if (!base_p_rcm.allFinite()) return failure(Status::invalid, "rcm is not finite");

  return detail::forward_map_unchecked(profile, base_T_h1, base_p_rcm);
}

namespace detail {

ForwardResult forward_map_unchecked(const InstrumentProfile& profile,
                                    const Eigen::Isometry3d& base_T_h1,
                                    const Eigen::Vector3d& base_p_rcm) noexcept {
  const ChainState<double> chain = evaluate_chain<double>(
      base_T_h1.linear(), base_T_h1.translation(), base_p_rcm, chain_geometry(profile));
  if (!(chain.q_norm > kMinPerpendicularDistance)) {
    return failure(Status::unreachable,
                   "the port lies on the handle-1 z axis: the chain is undefined");
  }
  if (!(chain.l0 * std::cos(chain.theta1) > profile.l12)) {
    return failure(Status::unreachable, "l0 cos(theta1) <= l12: handle 2 cannot reach the shaft");
  }
  if (!(profile.l1 > chain.l0)) {
    StatusText message;
    message.append_format("tip before the port: l0 = %g m is not shorter than l1 = %g m", chain.l0, profile.l1);
    return failure(Status::unreachable, message);
  }

  ForwardResult result;
  result.status = Status::ok;
  result.base_T_tt.linear() = chain.base_R_tt;
  result.base_T_tt.translation() = chain.base_p_tt;
  result.base_p_h2 = chain.base_p_h2;
  result.theta1 = chain.theta1;
  result.theta2 = chain.theta2;
  result.l0 = chain.l0;
  result.insertion = profile.l1 - chain.l0;
  result.within_limits = std::abs(chain.theta1) <= profile.theta_max &&
                         std::abs(chain.theta2) <= profile.theta_max;
  return result;
}

}  // namespace detail
}  // namespace lapsurgie::kinematics
