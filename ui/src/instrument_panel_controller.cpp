#include "lapsurgie/ui/instrument_panel_controller.hpp"

#include <QFile>
#include <Eigen/Geometry>
#include <filesystem>
#include <utility>

#include "lapsurgie/math/rotations.hpp"

namespace lapsurgie::ui {
namespace {

constexpr double kMillimetresPerMetre = 1000.0;

double to_mm(double metres) { return metres * kMillimetresPerMetre; }
double to_m(double millimetres) { return millimetres / kMillimetresPerMetre; }

Eigen::Vector3d metres_from_mm(const std::array<double, 3>& millimetres) {
  return {to_m(millimetres[0]), to_m(millimetres[1]), to_m(millimetres[2])};
}

std::array<double, 3> mm_from_metres(const Eigen::Vector3d& metres) {
  return {to_mm(metres.x()), to_mm(metres.y()), to_mm(metres.z())};
}

Eigen::Isometry3d tip_pose_from(const TipTargetInput& target) {
  Eigen::Isometry3d base_T_tt = Eigen::Isometry3d::Identity();
  base_T_tt.linear() = math::rot_z(math::deg_to_rad(target.yaw_deg)) *
                       math::rot_y(math::deg_to_rad(target.pitch_deg)) *
                       math::rot_x(math::deg_to_rad(target.roll_deg));
  base_T_tt.translation() = metres_from_mm(target.tip_position_mm);
  return base_T_tt;
}

PoseDisplay pose_display_from(const Eigen::Isometry3d& a_T_b) {
  const Eigen::Quaterniond q = math::canonical_quaternion(a_T_b.linear());
  return PoseDisplay{mm_from_metres(a_T_b.translation()), {q.x(), q.y(), q.z(), q.w()}};
}

InverseDisplay display_from(const kinematics::InverseResult& result) {
  InverseDisplay shown;
  shown.status = result.status;
  shown.theta1_deg = math::rad_to_deg(result.theta1);
  shown.theta2_deg = math::rad_to_deg(result.theta2);
  shown.insertion_mm = to_mm(result.insertion);
  shown.position_residual_mm = to_mm(result.position_residual);
  shown.orientation_residual_deg = math::rad_to_deg(result.orientation_residual);
  shown.iterations = result.iterations;
  shown.message = QString::fromStdString(result.error);
  if (result.base_T_h1) shown.handle = pose_display_from(*result.base_T_h1);
  if (result.base_T_ee) shown.wrist = pose_display_from(*result.base_T_ee);
  return shown;
}

}  // namespace

InstrumentPanelController::InstrumentPanelController(kinematics::InstrumentProfile profile,
                                                     QObject* parent)
    : QObject(parent), inverse_map_(std::move(profile)), target_(default_target()) {
  solve();
}

TipTargetInput InstrumentPanelController::default_target() {
  // 100 mm past a port at the origin, straight down: the shaft runs along −z.
  // Pitch 70° tilts the tip's x axis 20° off the shaft and roll 60° turns the
  // tilt so that both passive angles are small but not zero (lapsurgie-kin ik:
  // status ok, θ1 4.92°, θ2 −8.75°). Yaw, about the shaft here, only rolls it.
  TipTargetInput target;
  target.tip_position_mm = {0.0, 0.0, -100.0};
  target.roll_deg = 60.0;
  target.pitch_deg = 70.0;
  target.yaw_deg = 0.0;
  target.rcm_mm = {0.0, 0.0, 0.0};
  return target;
}

const kinematics::InstrumentProfile& InstrumentPanelController::profile() const {
  return inverse_map_.profile();
}

ProfileDisplay InstrumentPanelController::profile_display() const {
  const kinematics::InstrumentProfile& p = profile();
  ProfileDisplay shown;
  shown.name = QString::fromStdString(p.name);
  shown.note = QString::fromStdString(p.note);
  shown.l12_mm = to_mm(p.l12);
  shown.l1_mm = to_mm(p.l1);
  shown.k = p.k;
  shown.theta_max_deg = math::rad_to_deg(p.theta_max);
  shown.t_offset_mm = mm_from_metres(p.t_offset);
  shown.w_t_per_m = p.w_t;
  shown.w_a_per_rad = p.w_a;
  shown.jaw_max_deg = math::rad_to_deg(p.jaw_max);
  return shown;
}

std::optional<QString> InstrumentPanelController::load_profile_file(const QString& path) {
  auto loaded = kinematics::load_profile(std::filesystem::path(QFile::encodeName(path).toStdString()));
  if (!loaded) return QString::fromStdString(loaded.error().message);
  inverse_map_ = kinematics::InverseMap(std::move(loaded).value());
  emit profile_changed();
  solve();
  return std::nullopt;
}

void InstrumentPanelController::set_target(const TipTargetInput& target) {
  target_ = target;
  emit target_changed(target_);
  solve();
}

void InstrumentPanelController::solve() {
  // No seed: what the panel shows depends on the typed target alone, so a
  // technician can reproduce it with lapsurgie-kin.
  result_ = display_from(inverse_map_.solve(tip_pose_from(target_), metres_from_mm(target_.rcm_mm)));
  emit result_changed(result_);
}

}  // namespace lapsurgie::ui
