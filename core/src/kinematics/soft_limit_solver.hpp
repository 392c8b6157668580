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
};

/// Runs the minimisation from `start`; `problem.base_R_shaft_start()` must be `start`'s.
SoftLimitSolution minimise_soft_limit(const SoftLimitResidual& problem, const ShaftState& start);

}  // namespace lapsurgie::kinematics::detail
