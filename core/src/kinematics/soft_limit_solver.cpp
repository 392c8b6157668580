#include "soft_limit_solver.hpp"

#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

namespace lapsurgie::kinematics::detail {

SoftLimitSolution minimise_soft_limit(const SoftLimitResidual& problem, const ShaftState& start) {
  using Function = ceres::TinySolverAutoDiffFunction<SoftLimitResidual,
                                                     SoftLimitResidual::kResiduals,
                                                     SoftLimitResidual::kParameters>;
  using Solver = ceres::TinySolver<Function>;
  const Function function(problem);

  Solver::Parameters x;
  x << 0.0, 0.0, 0.0, start.depth, start.theta1, start.theta2;
  Eigen::Matrix<double, SoftLimitResidual::kResiduals, 1> start_residual;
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
  return solution;
}

}  // namespace lapsurgie::kinematics::detail
