#pragma once
// Numbers for people on the review pages: SI inside, mm / deg / px shown.

#include <QString>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace lapsurgie::ui::calibration::detail {

inline double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

inline QString number(double value, int decimals) { return QString::number(value, 'f', decimals); }

/// "12.3, -4.0, 250.1 mm" from metres.
inline QString position_mm(const Eigen::Vector3d& p, int decimals = 1) {
  return QStringLiteral("%1, %2, %3 mm")
      .arg(number(1e3 * p.x(), decimals), number(1e3 * p.y(), decimals), number(1e3 * p.z(), decimals));
}

/// "35.2° about (0.00, 0.71, 0.71)".
inline QString rotation_text(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd angle_axis(rotation);
  const Eigen::Vector3d& a = angle_axis.axis();
  return QStringLiteral("%1° about (%2, %3, %4)")
      .arg(number(degrees(angle_axis.angle()), 2), number(a.x(), 3), number(a.y(), 3), number(a.z(), 3));
}

/// Angle between two rotations, rad.
inline double rotation_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

}  // namespace lapsurgie::ui::calibration::detail
