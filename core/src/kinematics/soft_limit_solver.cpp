#include "soft_limit_solver.hpp"

#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include <Eigen/QR>

namespace lapsurgie::kinematics::detail {
namespace {

using Function = ceres::TinySolverAutoDiffFunction<SoftLimitResidual, SoftLimitResidual::kResiduals,
                                                   SoftLimitResidual::kParameters>;
using Parameters = Eigen::Matrix<double, SoftLimitResidual::kParameters, 1>;
using Residuals = Eigen::Matrix<double, SoftLimitResidual::kResiduals, 1>;

// Parameters [ω, d, θ1, θ2] of `start` itself: ω = 0 about the problem's own shaft frame.
Parameters parameters_at(const ShaftState& start) {
  Parameters x;
  x << 0.0, 0.0, 0.0, start.depth, start.theta1, start.theta2;
  return x;
}

}  // namespace

SoftLimitSolution minimise_soft_limit(const SoftLimitResidual& problem, const ShaftState& start) {
  using Solver = ceres::TinySolver<Function>;
  const Function function(problem);

  Solver::Parameters x = parameters_at(start);
  Residuals start_residual;
  problem(x.data(), start_residual.data());

  Solver solver;
  // TinySolver's function tolerance is absolute; made relative to the start
  // cost here, 100× stricter than SciPy's TRF (ftol = 1e-8): at 1e-8 about 1%
  // of the answers came out above SciPy's cost in the 7th digit.
  solver.options.function_tolerance = 1e-10 * 0.5 * start_residual.squaredNorm();
  solver.options.gradient_tolerance = 1e-10;
  solver.options.parameter_tolerance = 1e-10;
  solver.options.max_num_iterations = 100;
  const auto& summary = solver.Solve(function, &x);

  Eigen::Matrix3d delta_R;
  ceres::AngleAxisToRotationMatrix(x.data(), delta_R.data());
  SoftLimitSolution solution;
  solution.state.base_R_shaft = problem.base_R_shaft_start() * delta_R;
  solution.state.depth = x[3];
  solution.state.theta1 = x[4];
  solution.state.theta2 = x[5];
  solution.initial_cost = summary.initial_cost;
  solution.final_cost = summary.final_cost;
  solution.iterations = summary.iterations;
  solution.converged = summary.status != Solver::HIT_MAX_ITERATIONS;
  return solution;
}

LinearisedMinimum linearised_minimum(const SoftLimitResidual& problem, const ShaftState& at) {
  const Function function(problem);
  const Parameters x = parameters_at(at);
  Residuals r;
  Eigen::Matrix<double, SoftLimitResidual::kResiduals, SoftLimitResidual::kParameters> jacobian;
  function(x.data(), r.data(), jacobian.data());
  // Rank-revealing QR, not the normal equations: at the gimbal edge ψ and θ2
  // turn the tip about the same axis and J loses rank; a δ that missed the
  // model's minimum there would overestimate it, and the estimate is used to
  // skip a search.
  const Parameters delta = jacobian.colPivHouseholderQr().solve(-r);
  LinearisedMinimum out;
  out.cost = 0.5 * (r + jacobian * delta).squaredNorm();
  Eigen::Matrix3d delta_R;
  ceres::AngleAxisToRotationMatrix(delta.data(), delta_R.data());
  out.state.base_R_shaft = problem.base_R_shaft_start() * delta_R;
  out.state.depth = x[3] + delta[3];
  out.state.theta1 = x[4] + delta[4];
  out.state.theta2 = x[5] + delta[5];
  return out;
}

}  // namespace lapsurgie::kinematics::detail
