#pragma once
// The passive instrument chain of kinematics.md, templated on the scalar so
// that the forward map and the soft-limit residual (Ceres Jets) share one
// implementation. No validity checks here: forward_map() makes them.

#include <Eigen/Core>
#include <cmath>

#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::kinematics {

struct ChainGeometry {
  double l12;
  double l1;
  double k;
};

template <typename T>
struct ChainState {
  math::Matrix3<T> base_R_tt;
  math::Vector3<T> base_p_tt;
  math::Vector3<T> base_p_h2;
  math::Vector3<T> base_v;  ///< unit direction handle 2 → handle 1
  T theta1;
  T theta2;
  T l0;                     ///< |x_rcm − x_h2|
  T q_norm;                 ///< |q|: zero when the port lies on the handle-1 axis
};

/// F(P_h1, x_rcm) of kinematics.md.
template <typename T>
ChainState<T> evaluate_chain(const math::Matrix3<T>& base_R_h1, const math::Vector3<T>& base_p_h1,
                             const math::Vector3<T>& base_p_rcm, const ChainGeometry& geometry) {
  using std::atan2;
  using std::sqrt;
  ChainState<T> state;
  const math::Vector3<T> n1 = base_R_h1.col(2);
  const math::Vector3<T> n2 = base_p_rcm - base_p_h1;
  const math::Vector3<T> q = n2 - n1.dot(n2) * n1;
  state.q_norm = sqrt(q.squaredNorm());
  const math::Vector3<T> v = q / state.q_norm;
  state.base_v = v;
  state.base_p_h2 = base_p_h1 - T(geometry.l12) * v;
  const math::Vector3<T> h2_to_rcm = base_p_rcm - state.base_p_h2;
  state.l0 = sqrt(h2_to_rcm.squaredNorm());
  const math::Vector3<T> s = h2_to_rcm / state.l0;
  const math::Vector3<T> handle_x = base_R_h1.col(0);
  state.theta2 = atan2(handle_x.cross(v).dot(n1), handle_x.dot(v));
  state.theta1 = atan2(-n1.dot(s), v.dot(s));
  // R_tt = R_h1 Rz(θ2) Ry(θ1) · Ry(−kθ1) Rz(−kθ2); the two y turns are merged.
  state.base_R_tt = base_R_h1 * math::rot_z(state.theta2) *
                    math::rot_y(T(1.0 - geometry.k) * state.theta1) *
                    math::rot_z(T(-geometry.k) * state.theta2);
  state.base_p_tt = state.base_p_h2 + T(geometry.l1) * s;
  return state;
}

}  // namespace lapsurgie::kinematics
