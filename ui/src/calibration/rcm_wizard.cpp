#include "lapsurgie/ui/calibration/rcm_wizard.hpp"

#include <QPainter>
#include <utility>

#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/teleop/types.hpp"
#include "overlay_painting.hpp"
#include "review_format.hpp"
#include "session_adapters.hpp"

namespace lapsurgie::ui::calibration {
namespace {

namespace cal = lapsurgie::calibration;
using detail::number;

QString solved_text(const CalibrationSolution& solution) {
  const auto* r = std::get_if<cal::RcmResult>(&solution);
  if (r == nullptr) return {};
  return RcmWizard::tr("port spread %1 / %2 mm, rms %3 px")
      .arg(number(1e3 * r->port_spread[0], 2), number(1e3 * r->port_spread[1], 2), number(r->rms_reprojection_px, 3));
}

WizardTexts texts() {
  return WizardTexts{
      RcmWizard::tr("Ports (RCM)"),
      RcmWizard::tr("Finds both ports in the robot's base frame from the ArUco markers on the trainer box's lid, "
                    "seen by the calibration camera whose pose in the base frame is known."),
      RcmWizard::tr("Keep the trainer box and the calibration camera still; nothing may cover the markers. "
                    "Capture (or auto-capture) until enough images are kept."),
      RcmWizard::tr("The ports in the base frame. Over the live image: the computed ports (magenta), the "
                    "configured ports (yellow) and the board axes."),
      [](const cal::SessionProgress& progress) {
        return RcmWizard::tr("Images kept: %1 of %2").arg(progress.frames_kept).arg(progress.frames_needed);
      },
      &solved_text};
}

}  // namespace

QString intrinsics_size_problem(const std::optional<cal::CameraIntrinsics>& intrinsics,
                                const CalibrationFramePtr& frame) {
  if (!intrinsics || !frame) return {};
  if (intrinsics->width == frame->gray.width && intrinsics->height == frame->gray.height) return {};
  return CalibrationWizard::tr("the intrinsics are for %1 × %2 px images, the camera sends %3 × %4 px: calibrate "
                               "its intrinsics at this size first")
      .arg(intrinsics->width)
      .arg(intrinsics->height)
      .arg(frame->gray.width)
      .arg(frame->gray.height);
}

RcmWizard::RcmWizard(CalibrationFrameSource& source, RcmWizardInputs inputs, QWidget* parent)
    : CalibrationWizard(source, texts(), parent), inputs_(std::move(inputs)) {
  setObjectName(QStringLiteral("rcmWizard"));
  if (inputs_.board_file.empty()) {
    board_ = cal::shipped_trainer_board();
  } else if (auto loaded = cal::load_trainer_board(inputs_.board_file)) {
    board_ = std::move(loaded).value();
  } else {
    board_problem_ = QString::fromStdString(loaded.error().message);
  }
  refreshPrerequisites();
}

std::vector<Prerequisite> RcmWizard::prerequisites() const {
  std::vector<Prerequisite> needed;
  QString intrinsics_problem = inputs_.intrinsics_problem;
  if (!inputs_.intrinsics && intrinsics_problem.isEmpty()) intrinsics_problem = tr("none given");
  if (inputs_.intrinsics) {
    intrinsics_problem = QString::fromStdString(cal::find_intrinsics_violation(*inputs_.intrinsics));
  }
  needed.push_back({tr("Calibration camera intrinsics (run the intrinsics wizard first)"), intrinsics_problem});
  QString pose_problem = inputs_.camera_pose_problem;
  if (!inputs_.base_T_camera && pose_problem.isEmpty()) pose_problem = tr("none given");
  if (inputs_.base_T_camera) pose_problem.clear();
  needed.push_back({tr("Calibration camera pose in the base frame"), pose_problem});
  needed.push_back({board_ ? tr("Trainer board (%1)").arg(QString::fromStdString(board_->source))
                           : tr("Trainer board definition"),
                    board_problem_});
  needed.push_back({tr("Calibration directory"),
                    inputs_.calibration_directory.empty() ? tr("none configured: the result could not be saved")
                                                          : QString()});
  needed.push_back(imagesPrerequisite(intrinsics_size_problem(inputs_.intrinsics, source().latest())));
  return needed;
}

std::unique_ptr<SessionAdapter> RcmWizard::makeSession() const {
  return detail::make_rcm_adapter(cal::RcmSession(*board_, *inputs_.intrinsics, *inputs_.base_T_camera, inputs_.rules));
}

std::vector<ReviewRow> RcmWizard::reviewRows(const CalibrationSolution& solution) const {
  const auto* r = std::get_if<cal::RcmResult>(&solution);
  if (r == nullptr) return {{QStringLiteral("none"), tr("Result"), tr("not solved")}};
  std::vector<ReviewRow> rows;
  for (const teleop::Arm arm : teleop::kArms) {
    const auto i = teleop::index_of(arm);
    const QString name = QString::fromLatin1(teleop::to_string(arm).data());
    rows.push_back({QStringLiteral("port_%1").arg(name), tr("%1 port (base)").arg(name),
                    detail::position_mm(r->base_p_rcm[i], 2)});
    const auto& nominal = inputs_.nominal_base_p_rcm[i];
    rows.push_back({QStringLiteral("port_%1_from_nominal").arg(name), tr("%1 port from configured").arg(name),
                    nominal ? QStringLiteral("%1 mm").arg(number(1e3 * (r->base_p_rcm[i] - *nominal).norm(), 2))
                            : tr("no configured port to compare with")});
    rows.push_back({QStringLiteral("port_%1_spread").arg(name), tr("%1 port spread").arg(name),
                    QStringLiteral("%1 mm").arg(number(1e3 * r->port_spread[i], 3))});
  }
  rows.push_back({QStringLiteral("board_spread"), tr("Board spread"),
                  QStringLiteral("%1 mm, %2°")
                      .arg(number(1e3 * r->board_translation_spread, 3), number(detail::degrees(r->board_rotation_spread), 3))});
  rows.push_back({QStringLiteral("rms"), tr("Reprojection error (rms)"),
                  QStringLiteral("%1 px").arg(number(r->rms_reprojection_px, 3))});
  rows.push_back({QStringLiteral("frames"), tr("Images used / rejected"),
                  QStringLiteral("%1 / %2").arg(r->frames_used).arg(r->frames_rejected)});
  rows.push_back({QStringLiteral("markers"), tr("Markers used"), QString::number(r->markers_used)});
  rows.push_back({QStringLiteral("board_position"), tr("Board origin (base)"),
                  detail::position_mm(r->base_T_board.translation(), 2)});
  rows.push_back({QStringLiteral("board"), tr("Board"), QString::fromStdString(r->board)});
  return rows;
}

void RcmWizard::paintReview(QPainter& painter, const CalibrationFrame& /*frame*/, const cal::Detection& detection,
                            const CalibrationSolution& solution) const {
  detail::paint_detection(painter, detection);
  const auto* r = std::get_if<cal::RcmResult>(&solution);
  if (r == nullptr) return;
  const Eigen::Isometry3d camera_T_base = r->base_T_camera.inverse();
  detail::paint_axes(painter, r->intrinsics, camera_T_base * r->base_T_board, 0.05, tr("board"));
  std::vector<Eigen::Vector3d> nominal;
  std::vector<QString> nominal_labels;
  for (const teleop::Arm arm : teleop::kArms) {
    if (const auto& p = inputs_.nominal_base_p_rcm[teleop::index_of(arm)]) {
      nominal.push_back(camera_T_base * *p);
      nominal_labels.push_back(tr("%1 (configured)").arg(QString::fromLatin1(teleop::to_string(arm).data())));
    }
  }
  detail::paint_points(painter, r->intrinsics, nominal, nominal_labels, detail::kNominalColour, 10.0);
  detail::paint_points(painter, r->intrinsics, {camera_T_base * r->base_p_rcm[0], camera_T_base * r->base_p_rcm[1]},
                       {tr("left port"), tr("right port")}, detail::kComputedColour, 7.0);
}

std::filesystem::path RcmWizard::outputFile() const { return cal::rcm_file(inputs_.calibration_directory); }

std::string RcmWizard::solutionJson(const CalibrationSolution& solution) const {
  return cal::rcm_to_json(std::get<cal::RcmResult>(solution));
}

}  // namespace lapsurgie::ui::calibration
