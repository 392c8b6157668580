#include "lapsurgie/ui/calibration/registration_wizard.hpp"

#include <QPainter>
#include <utility>

#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/ui/calibration/rcm_wizard.hpp"
#include "overlay_painting.hpp"
#include "review_format.hpp"
#include "session_adapters.hpp"

namespace lapsurgie::ui::calibration {
namespace {

namespace cal = lapsurgie::calibration;
using detail::degrees;
using detail::number;

QString solved_text(const CalibrationSolution& solution) {
  const auto* r = std::get_if<cal::RegistrationResult>(&solution);
  if (r == nullptr) return {};
  return RegistrationWizard::tr("spread %1° / %2 mm, rms %3 px")
      .arg(number(degrees(r->rotation_spread), 3), number(1e3 * r->translation_spread, 2),
           number(r->rms_reprojection_px, 3));
}

WizardTexts texts(double rotation_rule) {
  return WizardTexts{
      RegistrationWizard::tr("Endoscope registration"),
      RegistrationWizard::tr("Finds where the endoscope is in the robot's base frame (base_T_cam) from the "
                             "ChArUco target on the right instrument's tip, seen by the endoscope in many tip "
                             "poses the robot reports."),
      RegistrationWizard::tr("Move the right instrument so the endoscope sees the target, hold it still, then "
                             "capture. Turn the tip between captures: the rotations must span enough range."),
      RegistrationWizard::tr("The endoscope's pose in the base frame. Over the live image: the base frame axes, "
                             "the ports and the tip (with the target's corners) through the new base_T_cam."),
      [rotation_rule](const cal::SessionProgress& progress) {
        return RegistrationWizard::tr("Rotation range: %1° of %2° needed")
            .arg(number(degrees(progress.coverage * rotation_rule), 1), number(degrees(rotation_rule), 1));
      },
      &solved_text};
}

}  // namespace

RegistrationWizard::RegistrationWizard(CalibrationFrameSource& source, RegistrationWizardInputs inputs,
                                       QWidget* parent)
    : CalibrationWizard(source, texts(inputs.rules.solve.min_rotation_range), parent), inputs_(std::move(inputs)) {
  setObjectName(QStringLiteral("registrationWizard"));
  if (inputs_.target_file.empty()) {
    target_ = cal::shipped_charuco_board();
  } else if (auto loaded = cal::load_charuco_board(inputs_.target_file)) {
    target_ = std::move(loaded).value();
  } else {
    target_problem_ = QString::fromStdString(loaded.error().message);
  }
  refreshPrerequisites();
}

std::vector<Prerequisite> RegistrationWizard::prerequisites() const {
  std::vector<Prerequisite> needed;
  QString intrinsics_problem = inputs_.intrinsics_problem;
  if (!inputs_.intrinsics && intrinsics_problem.isEmpty()) intrinsics_problem = tr("none given");
  if (inputs_.intrinsics) {
    intrinsics_problem = QString::fromStdString(cal::find_intrinsics_violation(*inputs_.intrinsics));
  }
  needed.push_back({tr("Endoscope intrinsics (run the intrinsics wizard first)"), intrinsics_problem});
  needed.push_back({target_ ? tr("Target on the right instrument (%1)").arg(QString::fromStdString(target_->source))
                            : tr("Target definition"),
                    target_problem_});
  needed.push_back({tr("Calibration directory"),
                    inputs_.calibration_directory.empty() ? tr("none configured: the result could not be saved")
                                                          : QString()});
  const CalibrationFramePtr& latest = source().latest();
  needed.push_back(imagesPrerequisite(intrinsics_size_problem(inputs_.intrinsics, latest)));
  needed.push_back({tr("Tip pose from the robot"),
                    latest && latest->tip.base_T_tip
                        ? QString()
                        : tr("none received yet: connect the robot (or the simulator) and check that the right "
                             "arm reports its wrist pose and the RCM is calibrated")});
  return needed;
}

std::unique_ptr<SessionAdapter> RegistrationWizard::makeSession() const {
  return detail::make_registration_adapter(cal::RegistrationSession(*target_, *inputs_.intrinsics, inputs_.rules));
}

std::vector<ReviewRow> RegistrationWizard::reviewRows(const CalibrationSolution& solution) const {
  const auto* r = std::get_if<cal::RegistrationResult>(&solution);
  if (r == nullptr) return {{QStringLiteral("none"), tr("Result"), tr("not solved")}};
  QString change = tr("no registration in use to compare with");
  if (inputs_.current_base_T_cam) {
    const auto& current = *inputs_.current_base_T_cam;
    change = QStringLiteral("%1 mm, %2°")
                 .arg(number(1e3 * (r->base_T_cam.translation() - current.translation()).norm(), 2),
                      number(degrees(detail::rotation_between(current.rotation(), r->base_T_cam.rotation())), 3));
  }
  return {
      {QStringLiteral("position"), tr("Endoscope position (base)"), detail::position_mm(r->base_T_cam.translation(), 2)},
      {QStringLiteral("rotation"), tr("Endoscope rotation (base)"), detail::rotation_text(r->base_T_cam.rotation())},
      {QStringLiteral("change"), tr("Change from the one in use"), change},
      {QStringLiteral("spread"), tr("Spread (rotation, translation)"),
       QStringLiteral("%1°, %2 mm").arg(number(degrees(r->rotation_spread), 3), number(1e3 * r->translation_spread, 2))},
      {QStringLiteral("rms"), tr("Reprojection error (rms)"),
       QStringLiteral("%1 px").arg(number(r->rms_reprojection_px, 3))},
      {QStringLiteral("poses"), tr("Poses used / rejected"),
       QStringLiteral("%1 / %2").arg(r->poses_used).arg(r->poses_rejected)},
      {QStringLiteral("rotation_range"), tr("Rotation range"),
       QStringLiteral("%1°").arg(number(degrees(r->rotation_range), 1))},
      {QStringLiteral("target_offset"), tr("Target on the tip"), detail::position_mm(r->gripper_T_target.translation(), 2)},
      {QStringLiteral("method"), tr("Method"), QString::fromStdString(r->method)},
  };
}

void RegistrationWizard::paintReview(QPainter& painter, const CalibrationFrame& frame, const cal::Detection& detection,
                                     const CalibrationSolution& solution) const {
  detail::paint_detection(painter, detection);
  const auto* r = std::get_if<cal::RegistrationResult>(&solution);
  if (r == nullptr) return;
  const Eigen::Isometry3d cam_T_base = r->base_T_cam.inverse();
  detail::paint_axes(painter, r->intrinsics, cam_T_base, 0.05, tr("base"));
  std::vector<Eigen::Vector3d> ports;
  std::vector<QString> labels;
  for (std::size_t i = 0; i < inputs_.base_p_rcm.size(); ++i) {
    if (!inputs_.base_p_rcm[i]) continue;
    ports.push_back(cam_T_base * *inputs_.base_p_rcm[i]);
    labels.push_back(i == 0 ? tr("left port") : tr("right port"));
  }
  detail::paint_points(painter, r->intrinsics, ports, labels, detail::kNominalColour, 8.0);
  if (!frame.tip.base_T_tip || !target_) {
    detail::paint_caption(painter, tr("No tip pose for this image"), frame.display.width());
    return;
  }
  const Eigen::Isometry3d cam_T_tip = cam_T_base * *frame.tip.base_T_tip;
  detail::paint_axes(painter, r->intrinsics, cam_T_tip, 0.01, tr("tip"));
  const Eigen::Isometry3d cam_T_target = cam_T_tip * r->gripper_T_target;
  std::vector<Eigen::Vector3d> corners;
  for (int id = 0; id < target_->corner_count(); ++id) corners.push_back(cam_T_target * target_->corner(id));
  detail::paint_crosses(painter, r->intrinsics, corners, detail::kComputedColour, 9.0);
  detail::paint_caption(painter, tr("Target corners through the robot and the new base_T_cam (×) over detected (□)"),
                        frame.display.width());
}

std::filesystem::path RegistrationWizard::outputFile() const {
  return cal::registration_file(inputs_.calibration_directory);
}

std::string RegistrationWizard::solutionJson(const CalibrationSolution& solution) const {
  return cal::registration_to_json(std::get<cal::RegistrationResult>(solution));
}

}  // namespace lapsurgie::ui::calibration
