#include "soft_limit_solver.hpp"

#include <ceres/tiny_solver.h>
#include <ceres/tiny_solver_autodiff_function.h>

#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::kinematics::detail {

double soft_limit_cost(const SoftLimitResidual& residual) {
  Eigen::Matrix<double, SoftLimitResidual::kParameters, 1> zero =
      Eigen::Matrix<double, SoftLimitResidual::kParameters, 1>::Zero();
  Eigen::Matrix<double, SoftLimitResidual::kResiduals, 1> r;
  residual(zero.data(), r.data());
  return 0.5 * r.squaredNorm();
}

SoftLimitSolution minimise_soft_limit(const SoftLimitResidual& residual) {
  using Function = ceres::TinySolverAutoDiffFunction<SoftLimitResidual,
                                                     SoftLimitResidual::kResiduals,
                                                     SoftLimitResidual::kParameters>;
  const Function function(residual);
  using Solver = ceres::TinySolver<Function>;
  Solver solver;
  // TinySolver's function tolerance is absolute; made relative to the start
  // cost here (SciPy's TRF uses ftol = 1e-8 relative: this is stricter).
  solver.options.function_tolerance = 1e-10 * soft_limit_cost(residual);
  solver.options.gradient_tolerance = 1e-10;
  solver.options.parameter_tolerance = 1e-10;
  solver.options.max_num_iterations = 100;

  Solver::Parameters delta = Solver::Parameters::Zero();
  const auto& summary = solver.Solve(function, &delta);

  Eigen::Matrix3d delta_R;
  ceres::AngleAxisToRotationMatrix(delta.data() + 3, delta_R.data());
  SoftLimitSolution solution;
  solution.base_T_h1 = Eigen::Isometry3d::Identity();
  solution.base_T_h1.linear() = residual.base_R_h1_start * delta_R;
  solution.base_T_h1.translation() = residual.base_p_h1_start + delta.head<3>();
  solution.initial_cost = summary.initial_cost;
  solution.final_cost = summary.final_cost;
  solution.iterations = summary.iterations;
  return solution;
}

}  // namespace lapsurgie::kinematics::detail
