#pragma once
// Elementary rotations and SO(3) helpers, templated so that the same code runs
// on doubles and on Ceres Jets (automatic differentiation).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace lapsurgie::math {

template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;

/// Right-handed rotation by `angle` about the x axis.
template <typename T>
Matrix3<T> rot_x(const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle);
  const T s = sin(angle);
  Matrix3<T> r;
  r << T(1), T(0), T(0), T(0), c, -s, T(0), s, c;
  return r;
}

/// Right-handed rotation by `angle` about the y axis.
template <typename T>
Matrix3<T> rot_y(const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle);
  const T s = sin(angle);
  Matrix3<T> r;
  r << c, T(0), s, T(0), T(1), T(0), -s, T(0), c;
  return r;
}

/// Right-handed rotation by `angle` about the z axis.
template <typename T>
Matrix3<T> rot_z(const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle);
  const T s = sin(angle);
  Matrix3<T> r;
  r << c, -s, T(0), s, c, T(0), T(0), T(0), T(1);
  return r;
}

/// SO(3) logarithm: the rotation vector (axis · angle, angle in [0, π]) of `a_R_b`.
inline Eigen::Vector3d so3_log(const Eigen::Matrix3d& a_R_b) {
  const Eigen::AngleAxisd angle_axis(a_R_b);
  return angle_axis.angle() * angle_axis.axis();
}

/// Angle in [0, π] of the rotation taking `a_R_b` to `a_R_c`.
inline double rotation_distance(const Eigen::Matrix3d& a_R_b, const Eigen::Matrix3d& a_R_c) {
  return Eigen::AngleAxisd(a_R_b.transpose() * a_R_c).angle();
}

/// A unit quaternion with w ≥ 0, the canonical one of the pair ±q.
inline Eigen::Quaterniond canonical_quaternion(const Eigen::Matrix3d& a_R_b) {
  Eigen::Quaterniond q(a_R_b);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

/// Wraps an angle into (−π, π].
inline double wrap_angle(double angle) {
  const double wrapped = std::remainder(angle, 2.0 * M_PI);
  return wrapped <= -M_PI ? wrapped + 2.0 * M_PI : wrapped;
}

inline constexpr double deg_to_rad(double degrees) { return degrees * M_PI / 180.0; }
inline constexpr double rad_to_deg(double radians) { return radians * 180.0 / M_PI; }

}  // namespace lapsurgie::math
