#include "lapsurgie/sim/peg_transfer_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace lapsurgie::sim::peg_transfer {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kRimSamples = 32;  // rim points tested against a peg: 1.6 mm apart

Eigen::Vector2d xy(const Eigen::Vector3d& p) { return p.head<2>(); }

}  // namespace

double rim_radius(const Ring& ring) { return 0.25 * (ring.inner_diameter + ring.outer_diameter); }

double rim_distance(const Eigen::Isometry3d& base_T_ring, const Ring& ring, const Eigen::Vector3d& p) {
  const Eigen::Vector3d v = p - base_T_ring.translation();
  const Eigen::Vector3d n = base_T_ring.linear().col(2);
  const double along = v.dot(n);
  const double radial = (v - along * n).norm();
  return std::hypot(along, radial - rim_radius(ring));
}

double peg_axis_offset(const Peg& peg, const Eigen::Vector3d& p) {
  return (xy(p) - xy(peg.base_p_foot)).norm();
}

double peg_top(const Peg& peg) { return peg.base_p_foot.z() + peg.height; }

bool inside_peg(const Peg& peg, const Eigen::Vector3d& p) {
  return peg_axis_offset(peg, p) < 0.5 * peg.diameter && p.z() >= peg.base_p_foot.z() &&
         p.z() <= peg_top(peg);
}

double ring_lowest_z(const Eigen::Isometry3d& base_T_ring, const Ring& ring) {
  const Eigen::Vector3d n = base_T_ring.linear().col(2);
  const double cos_tilt = std::abs(n.z());
  const double sin_tilt = std::sqrt(std::max(0.0, 1.0 - cos_tilt * cos_tilt));
  return base_T_ring.translation().z() - 0.5 * ring.outer_diameter * sin_tilt -
         0.5 * ring.thickness * cos_tilt;
}

bool ring_meets_peg(const Eigen::Isometry3d& base_T_ring, const Ring& ring, const Peg& peg) {
  const double reach = 0.5 * peg.diameter + 0.25 * (ring.outer_diameter - ring.inner_diameter);
  const double r = rim_radius(ring);
  for (int k = 0; k < kRimSamples; ++k) {
    const double a = 2.0 * kPi * k / kRimSamples;
    const Eigen::Vector3d q = base_T_ring * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0);
    if (peg_axis_offset(peg, q) < reach && q.z() >= peg.base_p_foot.z() &&
        q.z() <= peg_top(peg) + 0.5 * ring.thickness) {
      return true;
    }
  }
  return false;
}

Eigen::Vector3d straw_closest_point(const Eigen::Vector3d& base_p_center, const Eigen::Vector3d& base_axis,
                                    double length, const Eigen::Vector3d& p) {
  const double s = std::clamp((p - base_p_center).dot(base_axis), -0.5 * length, 0.5 * length);
  return base_p_center + s * base_axis;
}

double straw_horizontal_distance(const Eigen::Vector3d& base_p_center, const Eigen::Vector3d& base_axis,
                                 double length, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = straw_closest_point(base_p_center, base_axis, length, p);
  return (xy(p) - xy(q)).norm();
}

Eigen::Vector3d straw_push(const Eigen::Vector3d& base_p_center, const Eigen::Vector3d& base_axis,
                           const Straw& straw, const Eigen::Vector3d& p) {
  const double radius = 0.5 * straw.diameter;
  const Eigen::Vector3d q = straw_closest_point(base_p_center, base_axis, straw.length, p);
  const Eigen::Vector3d v = p - q;
  if (!(v.norm() < radius)) return Eigen::Vector3d::Zero();
  // Across the axis, horizontally: the straw rolls away from the tip.
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(base_axis).normalized();
  const double lateral = v.dot(across);
  const double height = v.z();
  const double needed = std::sqrt(std::max(0.0, radius * radius - height * height));
  const double side = lateral < 0.0 ? -1.0 : 1.0;  // tip on the +across side: straw goes −across
  return -side * (needed - std::abs(lateral)) * across;
}

}  // namespace lapsurgie::sim::peg_transfer
