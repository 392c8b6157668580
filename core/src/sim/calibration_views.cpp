#include "lapsurgie/sim/calibration_views.hpp"

#include <array>
#include <cmath>
#include <string>

#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/sim/calibration_targets.hpp"
#include "lapsurgie/sim/simulated_instrument.hpp"

namespace lapsurgie::sim {
namespace {

using teleop::Arm;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kParkedInsertion = 0.03;  // m below the port: above the endoscope's view
constexpr double kRegistrationCloser = 0.015;  // m: registration views nearer the lens than neutral

// The arm as a renderer sees it, for the wrist pose that reaches `target` (status ok).
Expected<ArmScene> arm_reaching(const kinematics::InstrumentProfile& profile,
                                const Eigen::Vector3d& port, const Eigen::Isometry3d& target,
                                InstrumentPose* reached = nullptr) {
  const kinematics::InverseMap inverse(profile);
  const kinematics::InverseResult solved = inverse.solve(target, port);
  if (solved.status != kinematics::Status::ok || !solved.base_T_ee) {
    return Error{"tip pose not reachable with status ok (" +
                 std::string(kinematics::to_string(solved.status)) + ": " + solved.error + ")"};
  }
  const SimulatedInstrument instrument(profile, port);
  const auto pose = instrument.at(*solved.base_T_ee);
  if (!pose) return pose.error();
  if (reached != nullptr) *reached = pose.value();
  ArmScene arm;
  arm.base_T_ee = pose->base_T_ee;
  arm.base_T_shaft = pose->base_T_shaft;
  arm.shaft_length = profile.l1;
  arm.base_T_tt = pose->base_T_tt;
  arm.base_p_rcm = port;
  arm.jaw = 0.0;
  return arm;
}

// `tip` turned by `rotation` (base frame) about `pivot` and shifted by `shift`.
Eigen::Isometry3d turned(const Eigen::Isometry3d& tip, const Eigen::Vector3d& pivot,
                         const Eigen::Matrix3d& rotation, const Eigen::Vector3d& shift) {
  Eigen::Isometry3d out = tip;
  out.linear() = rotation * tip.linear();
  out.translation() = pivot + rotation * (tip.translation() - pivot) + shift;
  return out;
}

Eigen::Matrix3d about(const Eigen::Vector3d& axis, double degrees) {
  return Eigen::AngleAxisd(degrees * kDeg, axis.normalized()).toRotationMatrix();
}

Eigen::Vector3d target_centre(const TrainerBox& box) {
  const calibration::CharucoBoardSpec& board = simulated_tip_target();
  const Eigen::Vector3d centre(0.5 * board.squares_x * board.square_length,
                               0.5 * board.squares_y * board.square_length, 0.0);
  return base_T_tip_target(box, box.neutral_tip(Arm::right)) * centre;
}

// The shift (base frame) that brings `base_p` onto the endoscope's optical
// axis and `closer` m nearer the lens: the calibration views are placed
// about the middle of the picture, wherever the neutral tip puts the target.
Eigen::Vector3d onto_the_axis(const TrainerBox& box, const Eigen::Vector3d& base_p, double closer) {
  const Eigen::Vector3d cam_p = box.base_T_cam.inverse() * base_p;
  return box.base_T_cam.linear() * Eigen::Vector3d(-cam_p.x(), -cam_p.y(), -closer);
}

}  // namespace

Expected<CalibrationScenes> CalibrationScenes::create(std::shared_ptr<const TrainerBox> box,
                                                      const kinematics::InstrumentProfile& profile) {
  CalibrationScenes out(box, profile);
  out.neutral_.box = box;
  for (Arm arm : teleop::kArms) {
    auto scene = arm_reaching(profile, box->port(arm), box->neutral_tip(arm));
    if (!scene) return Error{std::string(teleop::to_string(arm)) + " neutral tip: " + scene.error().message};
    out.neutral_.arms[teleop::index_of(arm)] = scene.value();
  }
  Eigen::Isometry3d parked = box->neutral_tip(Arm::left);
  const Eigen::Vector3d& port = box->port(Arm::left);
  parked.translation() = port + kParkedInsertion * (parked.translation() - port).normalized();
  auto left = arm_reaching(profile, port, parked);
  if (!left) return Error{"left arm parked tip: " + left.error().message};
  out.left_parked_ = left.value();
  return out;
}

Expected<PosedScene> CalibrationScenes::right_arm_at(const Eigen::Isometry3d& target) const {
  InstrumentPose reached;
  auto right = arm_reaching(profile_, box_->port(Arm::right), target, &reached);
  if (!right) return right.error();
  PosedScene out;
  out.scene = neutral_;
  out.scene.arms[teleop::index_of(Arm::left)] = left_parked_;
  out.scene.arms[teleop::index_of(Arm::right)] = right.value();
  out.base_T_gripper = reached.base_T_tt;
  out.base_T_ee = reached.base_T_ee;
  return out;
}

std::vector<PosedScene> CalibrationScenes::right_arm_at(
    const std::vector<Eigen::Isometry3d>& targets) const {
  std::vector<PosedScene> out;
  for (const Eigen::Isometry3d& target : targets) {
    if (auto posed = right_arm_at(target)) out.push_back(std::move(posed).value());
  }
  return out;
}

std::vector<Eigen::Isometry3d> registration_tip_targets(const TrainerBox& box) {
  const Eigen::Isometry3d& tip = box.neutral_tip(Arm::right);
  const Eigen::Vector3d pivot = target_centre(box);
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  struct Turn {
    Eigen::Vector3d axis;
    double degrees;
    Eigen::Vector3d shift_mm;
  };
  const std::array<Turn, 14> turns{{
      {x, 18, {0, 0, 0}},    {x, -18, {2, 0, 0}},   {y, 18, {0, 2, 0}},    {y, -18, {0, -2, 0}},
      {z, 20, {0, 0, -3}},   {z, -20, {0, 0, 3}},   {x + y, 15, {3, 3, 0}}, {x - y, -15, {-3, 3, 0}},
      {y + z, 14, {-2, -3, 2}}, {x + z, -14, {2, -2, -2}}, {x - z, 12, {0, 4, 0}},
      {y - z, -12, {4, 0, 0}}, {x, 8, {-4, -4, 0}},   {y, -8, {0, 0, 0}},
  }};
  // Mid-picture and 15 mm nearer than the neutral target: the nearer and
  // larger the target, the better each view's pose (and the registration).
  const Eigen::Vector3d centring = onto_the_axis(box, pivot, kRegistrationCloser);
  std::vector<Eigen::Isometry3d> out;
  for (const Turn& t : turns) {
    out.push_back(turned(tip, pivot, about(t.axis, t.degrees), centring + t.shift_mm * 1e-3));
  }
  return out;
}

std::vector<Eigen::Isometry3d> intrinsics_tip_targets(const TrainerBox& box) {
  const Eigen::Isometry3d& tip = box.neutral_tip(Arm::right);
  const Eigen::Vector3d pivot = target_centre(box);
  std::vector<Eigen::Isometry3d> out;
  // In the endoscope's own directions (base_T_cam), wherever it looks from:
  // a 3 × 3 grid across the picture (up, left), towards the lens, and tilts
  // about the image's axes, so the corners spread over the image and the
  // views are foreshortened enough to tell the focal length from the depth.
  const Eigen::Matrix3d& base_R_cam = box.base_T_cam.linear();
  const Eigen::Vector3d up = -base_R_cam.col(1);
  const Eigen::Vector3d left = -base_R_cam.col(0);
  const Eigen::Vector3d towards_lens = -base_R_cam.col(2);
  // The grid is centred on the optical axis at the target's depth, not on
  // the target's neutral place (which need not be mid-picture).
  const Eigen::Vector3d to_axis = onto_the_axis(box, pivot, 0.0);
  const std::array<double, 3> along_up{-0.016, 0.0, 0.016};
  const std::array<double, 3> along_left{-0.028, 0.0, 0.028};
  struct Variant {
    Eigen::Vector3d axis;
    double degrees;
    double depth;  // m towards the lens
  };
  const std::array<Variant, 3> variants{{{up, 28, 0.0}, {left, -28, -0.012}, {up + left, 18, 0.010}}};
  for (const Variant& v : variants) {
    for (const double du : along_up) {
      for (const double dl : along_left) {
        out.push_back(turned(tip, pivot, about(v.axis, (du + dl >= 0 ? 1 : -1) * v.degrees),
                             to_axis + du * up + dl * left + v.depth * towards_lens));
      }
    }
  }
  return out;
}

}  // namespace lapsurgie::sim
