#pragma once
// The distances the peg-transfer task's rules are written in (docs/study.md,
// "The simulated task"): from a tool tip to a ring's rim centreline or to a
// straw, horizontally from a point to a peg's axis, and where a ring comes
// to rest. Base frame, metres.

#include <Eigen/Geometry>

#include "lapsurgie/sim/trainer_box.hpp"

namespace lapsurgie::sim::peg_transfer {

/// Radius of a ring's rim centreline: (inner + outer) / 4.
[[nodiscard]] double rim_radius(const Ring& ring);

/// Distance from `p` to the circle of radius rim_radius(ring) around the
/// ring's centre in its plane (origin and z of `base_T_ring`).
[[nodiscard]] double rim_distance(const Eigen::Isometry3d& base_T_ring, const Ring& ring,
                                  const Eigen::Vector3d& p);

/// Horizontal (x-y) distance from `p` to the vertical axis of `peg`.
[[nodiscard]] double peg_axis_offset(const Peg& peg, const Eigen::Vector3d& p);

/// z of the top of `peg`.
[[nodiscard]] double peg_top(const Peg& peg);

/// Whether `p` is inside the solid cylinder of `peg` (floor to top).
[[nodiscard]] bool inside_peg(const Peg& peg, const Eigen::Vector3d& p);

/// The lowest z of a ring's solid at `base_T_ring` (tilt included).
[[nodiscard]] double ring_lowest_z(const Eigen::Isometry3d& base_T_ring, const Ring& ring);

/// Whether the ring's solid at `base_T_ring` meets `peg`'s cylinder: a point
/// of its rim centreline closer to the peg's axis than the peg radius plus
/// the rim's half width, between the floor and the peg's top.
[[nodiscard]] bool ring_meets_peg(const Eigen::Isometry3d& base_T_ring, const Ring& ring,
                                  const Peg& peg);

/// Closest point of a straw's axis segment to `p`.
[[nodiscard]] Eigen::Vector3d straw_closest_point(const Eigen::Vector3d& base_p_center,
                                                  const Eigen::Vector3d& base_axis, double length,
                                                  const Eigen::Vector3d& p);

/// How far a tip at `p` inside a straw pushes it: the horizontal shift of the
/// straw (across its axis, away from the tip) that puts `p` on its surface;
/// zero when `p` is outside the straw.
[[nodiscard]] Eigen::Vector3d straw_push(const Eigen::Vector3d& base_p_center,
                                         const Eigen::Vector3d& base_axis, const Straw& straw,
                                         const Eigen::Vector3d& p);

/// Horizontal distance from `p` to a straw's axis segment.
[[nodiscard]] double straw_horizontal_distance(const Eigen::Vector3d& base_p_center,
                                               const Eigen::Vector3d& base_axis, double length,
                                               const Eigen::Vector3d& p);

}  // namespace lapsurgie::sim::peg_transfer
