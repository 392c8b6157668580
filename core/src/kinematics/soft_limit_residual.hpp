#pragma once
// The paper's soft-limit residual (kinematics.md), over a local
// parametrisation of the handle pose around a start P0:
//   x_h1 = x0 + δp,   R_h1 = R0 · Exp(δω),   parameters [δp, δω].
// Templated so Ceres can differentiate it and the double path can report it.

#include <ceres/rotation.h>

#include <Eigen/Core>

#include "lapsurgie/kinematics/chain.hpp"

namespace lapsurgie::kinematics::detail {

struct SoftLimitResidual {
  static constexpr int kResiduals = 8;
  static constexpr int kParameters = 6;

  Eigen::Matrix3d base_R_h1_start;
  Eigen::Vector3d base_p_h1_start;
  Eigen::Vector3d base_p_rcm;
  Eigen::Matrix3d base_R_tt_target;
  Eigen::Vector3d base_p_tt_target;
  ChainGeometry geometry;
  double theta_max;
  double w_t;
  double w_a;

  template <typename T>
  bool operator()(const T* delta, T* residual) const {
    const Eigen::Map<const math::Vector3<T>> delta_p(delta);
    math::Matrix3<T> delta_R;
    ceres::AngleAxisToRotationMatrix(delta + 3, delta_R.data());  // column-major, like Eigen
    const math::Matrix3<T> base_R_h1 = base_R_h1_start.cast<T>() * delta_R;
    const math::Vector3<T> base_p_h1 = base_p_h1_start.cast<T>() + delta_p;
    const ChainState<T> chain =
        evaluate_chain<T>(base_R_h1, base_p_h1, base_p_rcm.cast<T>(), geometry);

    const math::Vector3<T> position_error = chain.base_p_tt - base_p_tt_target.cast<T>();
    const math::Matrix3<T> tt_R_target = chain.base_R_tt.transpose() * base_R_tt_target.cast<T>();
    for (int i = 0; i < 3; ++i) residual[i] = T(w_t) * position_error[i];
    ceres::RotationMatrixToAngleAxis(tt_R_target.data(), residual + 3);
    residual[6] = limit_excess(chain.theta1);
    residual[7] = limit_excess(chain.theta2);
    return true;
  }

  template <typename T>
  T limit_excess(const T& theta) const {
    using std::abs;
    const T excess = abs(theta) - T(theta_max);
    return excess > T(0) ? T(w_a) * excess : T(0);
  }
};

}  // namespace lapsurgie::kinematics::detail
