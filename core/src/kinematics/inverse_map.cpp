#include "lapsurgie/kinematics/inverse_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "closed_form.hpp"
#include "forward_chain.hpp"
#include "lapsurgie/kinematics/forward_map.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/math/validation.hpp"
#include "soft_limit_search.hpp"

namespace lapsurgie::kinematics {
namespace {

InverseResult failure(Status status, const StatusText& message) {
  InverseResult result;
  result.status = status;
  result.error = message;
  return result;
}

bool within(double theta, double limit) { return std::abs(theta) <= limit + 1e-12; }

}  // namespace

InverseMap::InverseMap(InstrumentProfile profile, InverseTolerances tolerances)
    : profile_(std::move(profile)),
      tolerances_(tolerances),
      profile_violation_(find_profile_violation(profile_)) {}

InverseResult InverseMap::solve(const Eigen::Isometry3d& base_T_tt_target,
                                const Eigen::Vector3d& base_p_rcm,
                                const std::optional<Eigen::Isometry3d>& base_T_h1_seed) const
    noexcept {
  try {
    return solve_checked(base_T_tt_target, base_p_rcm, base_T_h1_seed);
  } catch (const std::exception& error) {
    return failure(Status::invalid, StatusText("inverse map failed: ").append(error.what()));
  } catch (...) {
    return failure(Status::invalid, "inverse map failed with an unknown error");
  }
}

InverseResult InverseMap::solve_checked(
    const Eigen::Isometry3d& base_T_tt_target, const Eigen::Vector3d& base_p_rcm,
    const std::optional<Eigen::Isometry3d>& base_T_h1_seed) const {
  if (profile_violation_) return failure(Status::invalid, StatusText("bad instrument profile: ").append(*profile_violation_));
  if (!math::is_valid_transform(base_T_tt_target, 1e-6)) {
    return failure(Status::invalid, "tip target is not a finite rigid transform");
  }
  if (!base_p_rcm.allFinite()) return failure(Status::invalid, "rcm is not finite");
  const double depth = (base_T_tt_target.translation() - base_p_rcm).norm();
  if (depth <= tolerances_.at_port) {
    return failure(Status::invalid, "tip target at the port: the shaft direction is undefined");
  }
  if (depth >= profile_.l1) {
    StatusText message;
    message.append_format("tip target %g m past the port: deeper than the shaft allows (l1 = %g m)", depth,
                          profile_.l1);
    return failure(Status::unreachable, message);
  }

  const detail::ShaftGeometry shaft =
      detail::shaft_geometry(profile_, base_T_tt_target.translation(), base_p_rcm);
  const Eigen::Matrix3d s0_R_tt = shaft.base_R_s0.transpose() * base_T_tt_target.linear();
  detail::ExactAngles exact = detail::principal_angles(profile_, s0_R_tt, 0.0);
  const auto in_limits = [&](const detail::ExactAngles& angles) {
    return within(angles.theta1, profile_.theta_max) && within(angles.theta2, profile_.theta_max);
  };

  // The seed is used, and so mapped forward, only where it matters: as a start
  // for the soft-limit solve, and to pick θ2 at the gimbal edge. It must be a
  // valid chain itself.
  const bool at_edge = detail::at_gimbal_edge(s0_R_tt);
  std::optional<ForwardResult> seed_chain;
  if (base_T_h1_seed && (at_edge || !in_limits(exact))) {
    ForwardResult chain = detail::forward_map_unchecked(profile_, *base_T_h1_seed, base_p_rcm);
    if (chain.ok() && math::is_valid_transform(*base_T_h1_seed, 1e-6)) seed_chain = chain;
  }
  if (at_edge && seed_chain) {
    exact = detail::principal_angles(
        profile_, s0_R_tt, std::clamp(seed_chain->theta2, -profile_.theta_max, profile_.theta_max));
  }

  InverseResult result;
  Eigen::Isometry3d base_T_h1;
  if (in_limits(exact)) {
    if (!(shaft.l0 * std::cos(exact.theta1) > profile_.l12)) {
      return failure(Status::unreachable,
                     "l0 cos(theta1) <= l12: handle 2 cannot reach the shaft at this insertion");
    }
    base_T_h1 = detail::handle_pose(profile_, shaft, exact);
    result.status = Status::ok;
  } else {
    std::optional<detail::ShaftState> seed;
    if (seed_chain) {
      seed = detail::ShaftState{base_T_h1_seed->linear() * math::rot_z(seed_chain->theta2) *
                                    math::rot_y(seed_chain->theta1),
                                seed_chain->insertion, seed_chain->theta1, seed_chain->theta2};
    }
    const detail::SoftLimitProblem problem{profile_, shaft,
                                           {exact, detail::other_branch(profile_, exact)},
                                           base_T_tt_target, base_p_rcm};
    const auto solution = detail::search_soft_limit(problem, seed);
    if (!solution) {
      return failure(Status::unreachable,
                     "no valid chain within the limits reaches this target (l0 cos(theta1) <= l12)");
    }
    base_T_h1 = detail::handle_pose(profile_, base_p_rcm, solution->state);
    result.iterations = solution->iterations;
    result.limit_active = true;
    result.status = Status::limited;
    // Formatted in place, not a stream: this runs on every limited solve of the loop.
    result.error.clear();
    result.error.append_format("exact solution needs theta1 = %.4g deg, theta2 = %.4g deg beyond the limit of %.4g deg",
                               math::rad_to_deg(exact.theta1), math::rad_to_deg(exact.theta2),
                               math::rad_to_deg(profile_.theta_max));
  }

  // Verification: the returned figures are those of the forward map of the
  // returned pose, never the solver's own.
  const ForwardResult check = detail::forward_map_unchecked(profile_, base_T_h1, base_p_rcm);
  if (!check.ok()) return failure(Status::unreachable, StatusText("verification failed: ").append(check.error));
  result.theta1 = check.theta1;
  result.theta2 = check.theta2;
  result.insertion = check.insertion;
  result.position_residual = (check.base_T_tt.translation() - base_T_tt_target.translation()).norm();
  result.orientation_residual =
      math::rotation_distance(check.base_T_tt.linear(), base_T_tt_target.linear());
  if (result.status == Status::ok &&
      (result.position_residual > tolerances_.exact_position ||
       result.orientation_residual > tolerances_.exact_orientation)) {
    StatusText message;
    message.append_format("verification failed: closed-form residual %g m, %g rad", result.position_residual,
                          result.orientation_residual);
    return failure(Status::unreachable, message);
  }
  const double overshoot_limit = profile_.theta_max + tolerances_.limit_overshoot;
  if (!within(result.theta1, overshoot_limit) || !within(result.theta2, overshoot_limit)) {
    StatusText message;
    message.append_format("verification failed: soft-limit answer has theta1 = %.4g deg, theta2 = %.4g deg",
                          math::rad_to_deg(result.theta1), math::rad_to_deg(result.theta2));
    return failure(Status::unreachable, message);
  }
  result.base_T_h1 = base_T_h1;
  result.base_T_ee = ee_from_handle(profile_, base_T_h1);
  return result;
}

}  // namespace lapsurgie::kinematics
