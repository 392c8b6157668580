#include "lapsurgie/teleop/master_mapping.hpp"

#include <cmath>
#include <stdexcept>

#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::teleop {
namespace {

bool positive_finite(double value) { return std::isfinite(value) && value > 0.0; }

// Re-anchoring at the published target chains products of rotations across
// clutches; projecting back onto SO(3) keeps rounding from accumulating.
Eigen::Matrix3d orthonormalized(const Eigen::Matrix3d& r) {
  return Eigen::Quaterniond(r).normalized().toRotationMatrix();
}

}  // namespace

MasterMapping::MasterMapping(const Eigen::Isometry3d& base_T_cam,
                             const Eigen::Matrix3d& view_R_master, double scale,
                             bool absolute_orientation, double absolute_orientation_gate)
    : base_R_cam_(orthonormalized(base_T_cam.linear())),
      view_R_master_(orthonormalized(view_R_master)),
      scale_(scale),
      absolute_requested_(absolute_orientation),
      gate_(absolute_orientation_gate) {
  if (!positive_finite(scale))
    throw std::invalid_argument("MasterMapping: scale must be finite and > 0");
  if (!positive_finite(absolute_orientation_gate)) {
    throw std::invalid_argument("MasterMapping: absolute-orientation gate must be finite and > 0");
  }
  state_.mode =
      absolute_requested_ ? OrientationMode::waiting_for_alignment : OrientationMode::relative;
}

MasterMapping::MasterMapping(const TeleopConfig& config)
    : MasterMapping(config.base_T_cam, config.view_R_master, config.scale,
                    config.absolute_orientation, config.limits.absolute_orientation_gate) {}

void MasterMapping::anchor(const Eigen::Isometry3d& master_T_m,
                           const Eigen::Isometry3d& base_T_tt_current) {
  // view_T_master has no translation: view_p_m = view_R_master · master_p_m.
  view_p_m0_ = view_R_master_ * master_T_m.translation();
  view_R_m0_ = view_R_master_ * master_T_m.linear();
  base_T_tt0_ = Eigen::Isometry3d::Identity();
  base_T_tt0_.linear() = orthonormalized(base_T_tt_current.linear());
  base_T_tt0_.translation() = base_T_tt_current.translation();
  anchored_ = true;
  // A new anchor re-decides absolute mode: the master may have turned while clutched.
  if (absolute_requested_) state_.mode = OrientationMode::waiting_for_alignment;
  update_orientation_state(master_T_m, base_T_tt0_.linear());
}

std::optional<Eigen::Isometry3d> MasterMapping::target(const Eigen::Isometry3d& master_T_m) {
  if (!anchored_) return std::nullopt;
  const Eigen::Vector3d view_p_m = view_R_master_ * master_T_m.translation();
  const Eigen::Matrix3d view_R_m = view_R_master_ * master_T_m.linear();

  Eigen::Isometry3d base_T_tt = Eigen::Isometry3d::Identity();
  base_T_tt.translation() =
      base_T_tt0_.translation() + scale_ * base_R_cam_ * (view_p_m - view_p_m0_);
  const Eigen::Matrix3d relative = base_R_cam_ * (view_R_m * view_R_m0_.transpose()) *
                                   base_R_cam_.transpose() * base_T_tt0_.linear();
  if (state_.mode == OrientationMode::waiting_for_alignment)
    update_orientation_state(master_T_m, relative);
  if (state_.mode == OrientationMode::absolute) {
    base_T_tt.linear() = orthonormalized(absolute_orientation(master_T_m));
    state_.misalignment = 0.0;
  } else {
    base_T_tt.linear() = orthonormalized(relative);
  }
  return base_T_tt;
}

bool MasterMapping::set_scale(double scale, const Eigen::Isometry3d& master_T_m,
                              const Eigen::Isometry3d& base_T_tt_current) {
  if (!positive_finite(scale)) return false;
  scale_ = scale;
  // The operator did not re-align: an engaged absolute mode stays engaged
  // (the published target already follows the master, so nothing jumps).
  const bool was_absolute = absolute_active();
  anchor(master_T_m, base_T_tt_current);
  if (was_absolute) {
    state_.mode = OrientationMode::absolute;
    state_.misalignment = 0.0;
  }
  return true;
}

void MasterMapping::set_absolute_orientation(bool requested) {
  absolute_requested_ = requested;
  state_.mode = requested ? OrientationMode::waiting_for_alignment : OrientationMode::relative;
  state_.misalignment = 0.0;
}

double MasterMapping::misalignment(const Eigen::Isometry3d& master_T_m,
                                   const Eigen::Matrix3d& base_R_tt) const {
  return math::rotation_distance(base_R_tt, absolute_orientation(master_T_m));
}

Eigen::Matrix3d MasterMapping::absolute_orientation(const Eigen::Isometry3d& master_T_m) const {
  return base_R_cam_ * view_R_master_ * master_T_m.linear();
}

void MasterMapping::update_orientation_state(const Eigen::Isometry3d& master_T_m,
                                             const Eigen::Matrix3d& base_R_tt) {
  if (!absolute_requested_) {
    state_ = OrientationState{};
    return;
  }
  state_.misalignment = misalignment(master_T_m, base_R_tt);
  if (state_.mode == OrientationMode::waiting_for_alignment && state_.misalignment <= gate_) {
    state_.mode = OrientationMode::absolute;
  }
}

ClutchEdge ClutchTracker::update(bool pressed) {
  const bool was = pressed_;
  pressed_ = pressed;
  if (pressed && !was) return ClutchEdge::pressed;
  if (!pressed && was) return ClutchEdge::released;
  return ClutchEdge::none;
}

}  // namespace lapsurgie::teleop
