#pragma once
// The paper's soft-limit residual (kinematics.md),
//   r = [w_t (x_tt − x_tt*); log(R_ttᵀ R_tt*); w_a max(0,|θ1|−θmax); w_a max(0,|θ2|−θmax)],
// evaluated in the chain's own coordinates instead of the raw handle pose:
//   R_shaft = R_start · Exp(ω),  x_tt = x_rcm + d · R_shaft e_x,
//   R_tt = R_shaft Ry(−kθ1) Rz(−kθ2),   parameters [ω, d, θ1, θ2].
// Every valid handle pose has exactly one such description (the closed form
// maps between them), so the cost is the same function of the pose; the shaft
// passes through the port by construction, which makes the problem smaller
// and better conditioned than over P_h1. Templated for Ceres' autodiff.

#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>

#include "closed_form.hpp"
#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::kinematics::detail {

class SoftLimitResidual {
 public:
  static constexpr int kResiduals = 8;
  static constexpr int kParameters = 6;

  SoftLimitResidual(const Eigen::Matrix3d& base_R_shaft_start, const Eigen::Vector3d& base_p_rcm,
                    const Eigen::Isometry3d& base_T_tt_target, double k, double theta_max,
                    double w_t, double w_a)
      : base_R_shaft_start_(base_R_shaft_start),
        base_p_rcm_(base_p_rcm),
        base_p_tt_target_(base_T_tt_target.translation()),
        k_(k),
        theta_max_(theta_max),
        w_t_(w_t),
        w_a_(w_a) {
    // start_R_target as a w, x, y, z quaternion, Ceres' order.
    const Eigen::Quaterniond q(base_R_shaft_start.transpose() * base_T_tt_target.linear());
    start_q_target_ = {q.w(), q.x(), q.y(), q.z()};
  }

  [[nodiscard]] const Eigen::Matrix3d& base_R_shaft_start() const { return base_R_shaft_start_; }

  template <typename T>
  bool operator()(const T* x, T* residual) const {
    using std::cos;
    using std::sin;
    // δR = Exp(ω) as a quaternion; the shaft axis s = R_start δR e_x.
    T delta_q[4];
    ceres::AngleAxisToQuaternion(x, delta_q);
    const T unit_x[3] = {T(1), T(0), T(0)};
    T start_s[3];
    ceres::UnitQuaternionRotatePoint(delta_q, unit_x, start_s);
    const T& depth = x[3];
    const T& theta1 = x[4];
    const T& theta2 = x[5];
    for (int i = 0; i < 3; ++i) {
      const T base_s = T(base_R_shaft_start_(i, 0)) * start_s[0] +
                       T(base_R_shaft_start_(i, 1)) * start_s[1] +
                       T(base_R_shaft_start_(i, 2)) * start_s[2];
      residual[i] = T(w_t_) * (T(base_p_rcm_[i]) + depth * base_s - T(base_p_tt_target_[i]));
    }
    // tt_R_target = R_ttᵀ R* = Rz(kθ2) Ry(kθ1) δRᵀ · start_R_target, composed as quaternions.
    const T half2 = T(0.5 * k_) * theta2;
    const T half1 = T(0.5 * k_) * theta1;
    const T zy[4] = {cos(half2) * cos(half1), -sin(half2) * sin(half1), cos(half2) * sin(half1),
                     sin(half2) * cos(half1)};
    const T delta_q_inverse[4] = {delta_q[0], -delta_q[1], -delta_q[2], -delta_q[3]};
    T zy_delta[4];
    ceres::QuaternionProduct(zy, delta_q_inverse, zy_delta);
    const T target[4] = {T(start_q_target_[0]), T(start_q_target_[1]), T(start_q_target_[2]),
                         T(start_q_target_[3])};
    T error_q[4];
    ceres::QuaternionProduct(zy_delta, target, error_q);
    ceres::QuaternionToAngleAxis(error_q, residual + 3);
    residual[6] = limit_excess(theta1);
    residual[7] = limit_excess(theta2);
    return true;
  }

 private:
  template <typename T>
  T limit_excess(const T& theta) const {
    using std::abs;
    const T excess = abs(theta) - T(theta_max_);
    return excess > T(0) ? T(w_a_) * excess : T(0);
  }

  Eigen::Matrix3d base_R_shaft_start_;
  Eigen::Vector3d base_p_rcm_;
  Eigen::Vector3d base_p_tt_target_;
  std::array<double, 4> start_q_target_{};
  double k_;
  double theta_max_;
  double w_t_;
  double w_a_;
};

}  // namespace lapsurgie::kinematics::detail
