#pragma once
// Minimises ½|r|² of SoftLimitResidual with Ceres' dense Levenberg-Marquardt
// (TinySolver: no allocation, fit for a fixed 8×6 problem in a 1 kHz loop).

#include "soft_limit_residual.hpp"

namespace lapsurgie::kinematics::detail {

struct SoftLimitSolution {
  ShaftState state;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int iterations = 0;
  bool converged = false;  ///< stopped on a tolerance, not on the iteration limit
};

/// Runs the minimisation from `start`; `problem.base_R_shaft_start()` must be `start`'s.
SoftLimitSolution minimise_soft_limit(const SoftLimitResidual& problem, const ShaftState& start);

struct LinearisedMinimum {
  double cost = 0.0;  ///< ½|r + J δ|² at the model's minimiser δ
  ShaftState state;   ///< the chain at `at` + δ
};

/// The minimum of the Gauss-Newton model ½|r + J δ|² at `at` (the hinge rows of
/// angles inside their limit drop out): the cost of the basin around `at` if the
/// chain were linear there, and where the model puts its minimum. At an exact
/// (beyond-the-limit) solution it estimates that basin's soft-limit minimum
/// (soft_limit_search.cpp says how far off it may be). `problem.base_R_shaft_start()`
/// must be `at`'s.
LinearisedMinimum linearised_minimum(const SoftLimitResidual& problem, const ShaftState& at);

}  // namespace lapsurgie::kinematics::detail
