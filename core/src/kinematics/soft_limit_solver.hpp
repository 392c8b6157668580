#pragma once
// Minimises ½|r|² of SoftLimitResidual with Ceres' dense Levenberg-Marquardt
// (TinySolver: no allocation, fit for a fixed 8×6 problem in a 1 kHz loop).

#include <Eigen/Geometry>

#include "soft_limit_residual.hpp"

namespace lapsurgie::kinematics::detail {

struct SoftLimitSolution {
  Eigen::Isometry3d base_T_h1;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int iterations = 0;
};

/// ½|r|² of the residual at the start pose itself (δ = 0).
double soft_limit_cost(const SoftLimitResidual& residual);

/// Runs the minimisation from the residual's start pose.
SoftLimitSolution minimise_soft_limit(const SoftLimitResidual& residual);

}  // namespace lapsurgie::kinematics::detail
