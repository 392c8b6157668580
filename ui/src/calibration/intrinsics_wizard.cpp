#include "lapsurgie/ui/calibration/intrinsics_wizard.hpp"

#include <QComboBox>
#include <QPainter>
#include <utility>

#include "lapsurgie/calibration/calibration_files.hpp"
#include "lapsurgie/calibration/solvers.hpp"
#include "overlay_painting.hpp"
#include "review_format.hpp"
#include "session_adapters.hpp"

namespace lapsurgie::ui::calibration {
namespace {

namespace cal = lapsurgie::calibration;
using detail::number;

QString coverage_text(const cal::SessionProgress& progress, double rule) {
  return IntrinsicsWizard::tr("Image covered by corners: %1 % (needs %2 %)")
      .arg(number(100.0 * progress.coverage, 0), number(100.0 * rule, 0));
}

QString solved_text(const CalibrationSolution& solution) {
  const auto* result = std::get_if<cal::IntrinsicsResult>(&solution);
  if (result == nullptr) return {};
  return IntrinsicsWizard::tr("fx %1 px, fy %2 px, rms %3 px")
      .arg(number(result->intrinsics.fx, 1), number(result->intrinsics.fy, 1), number(result->rms_reprojection_px, 3));
}

WizardTexts texts(double coverage_rule) {
  return WizardTexts{
      IntrinsicsWizard::tr("Camera intrinsics"),
      IntrinsicsWizard::tr("Calibrates the lens of one camera (focal lengths, principal point, distortion) from "
                           "a ChArUco board shown to it in many positions."),
      IntrinsicsWizard::tr("Hold the ChArUco board still in front of the camera, then capture. Move it between "
                           "captures: near the corners and edges of the image, tilted left, right, up and down."),
      IntrinsicsWizard::tr("The lens model the images gave. Over the live image: the detected corners (squares) "
                           "and where the new model puts them (crosses) — they should coincide."),
      [coverage_rule](const cal::SessionProgress& progress) { return coverage_text(progress, coverage_rule); },
      &solved_text};
}

}  // namespace

IntrinsicsWizard::IntrinsicsWizard(CalibrationFrameSource& source, IntrinsicsWizardInputs inputs, QWidget* parent)
    : CalibrationWizard(source, texts(inputs.rules.min_coverage), parent), inputs_(std::move(inputs)) {
  setObjectName(QStringLiteral("intrinsicsWizard"));
  if (inputs_.board_file.empty()) {
    board_ = cal::shipped_charuco_board();
  } else if (auto loaded = cal::load_charuco_board(inputs_.board_file)) {
    board_ = std::move(loaded).value();
  } else {
    board_problem_ = QString::fromStdString(loaded.error().message);
  }
  if (inputs_.camera.empty()) {
    camera_choice_ = new QComboBox(this);
    camera_choice_->setObjectName(QStringLiteral("cameraChoice"));
    camera_choice_->addItem(tr("— choose the camera —"), QString());
    for (const std::string& camera : inputs_.cameras) {
      camera_choice_->addItem(QString::fromStdString(camera), QString::fromStdString(camera));
    }
    prerequisitesPage()->addControl(tr("Camera:"), camera_choice_);
    connect(camera_choice_, &QComboBox::currentIndexChanged, this, [this] {
      refreshPrerequisites();
      if (!camera().isEmpty()) emit cameraChosen(camera());
    });
  }
  refreshPrerequisites();
}

QString IntrinsicsWizard::camera() const {
  if (camera_choice_ == nullptr) return QString::fromStdString(inputs_.camera);
  return camera_choice_->currentData().toString();
}

std::vector<Prerequisite> IntrinsicsWizard::prerequisites() const {
  std::vector<Prerequisite> needed;
  needed.push_back({tr("The camera to calibrate"), camera().isEmpty() ? tr("choose it above") : QString()});
  needed.push_back({board_ ? tr("ChArUco board (%1)").arg(QString::fromStdString(board_->source))
                           : tr("ChArUco board definition"),
                    board_problem_});
  needed.push_back({tr("Calibration directory"),
                    inputs_.calibration_directory.empty() ? tr("none configured: the result could not be saved")
                                                          : QString()});
  needed.push_back(imagesPrerequisite());
  return needed;
}

std::unique_ptr<SessionAdapter> IntrinsicsWizard::makeSession() const {
  return detail::make_intrinsics_adapter(cal::IntrinsicsSession(camera().toStdString(), *board_, inputs_.rules));
}

std::vector<ReviewRow> IntrinsicsWizard::reviewRows(const CalibrationSolution& solution) const {
  const auto* r = std::get_if<cal::IntrinsicsResult>(&solution);
  if (r == nullptr) return {{QStringLiteral("none"), tr("Result"), tr("not solved")}};
  const cal::CameraIntrinsics& k = r->intrinsics;
  const auto& d = k.distortion;
  auto with_stddev = [](double value, double stddev) {
    return QStringLiteral("%1 ± %2 px").arg(number(value, 2), number(stddev, 2));
  };
  return {
      {QStringLiteral("camera"), tr("Camera"), QString::fromStdString(r->camera)},
      {QStringLiteral("image"), tr("Image size"), QStringLiteral("%1 × %2 px").arg(k.width).arg(k.height)},
      {QStringLiteral("fx"), tr("fx"), with_stddev(k.fx, r->stddev_px[0])},
      {QStringLiteral("fy"), tr("fy"), with_stddev(k.fy, r->stddev_px[1])},
      {QStringLiteral("cx"), tr("cx"), with_stddev(k.cx, r->stddev_px[2])},
      {QStringLiteral("cy"), tr("cy"), with_stddev(k.cy, r->stddev_px[3])},
      {QStringLiteral("distortion"), tr("Distortion k1 k2 p1 p2 k3"),
       QStringLiteral("%1  %2  %3  %4  %5")
           .arg(number(d[0], 4), number(d[1], 4), number(d[2], 5), number(d[3], 5), number(d[4], 4))},
      {QStringLiteral("rms"), tr("Reprojection error (rms)"), QStringLiteral("%1 px").arg(number(r->rms_reprojection_px, 3))},
      {QStringLiteral("worst_frame"), tr("Worst image (rms)"), QStringLiteral("%1 px").arg(number(r->max_frame_rms_px, 3))},
      {QStringLiteral("frames"), tr("Images / corners used"),
       QStringLiteral("%1 / %2").arg(r->frames_used).arg(r->corners_used)},
      {QStringLiteral("coverage"), tr("Image covered"), QStringLiteral("%1 %").arg(number(100.0 * r->coverage, 0))},
      {QStringLiteral("board"), tr("Board"), QString::fromStdString(r->board)},
  };
}

void IntrinsicsWizard::paintReview(QPainter& painter, const CalibrationFrame& frame, const cal::Detection& detection,
                                   const CalibrationSolution& solution) const {
  const auto* r = std::get_if<cal::IntrinsicsResult>(&solution);
  detail::paint_detection(painter, detection);
  if (r == nullptr || !board_) return;
  const auto pose = cal::charuco_pose(detection, *board_, r->intrinsics);
  if (!pose) {
    detail::paint_caption(painter, tr("Show the board to see the reprojected corners"), frame.display.width());
    return;
  }
  std::vector<Eigen::Vector3d> cam_p;
  for (const cal::DetectedCorner& corner : detection.corners) cam_p.push_back(pose->cam_T_board * board_->corner(corner.id));
  detail::paint_crosses(painter, r->intrinsics, cam_p, detail::kComputedColour, 9.0);
  detail::paint_axes(painter, r->intrinsics, pose->cam_T_board, board_->square_length * 2.0, QString());
  detail::paint_caption(painter,
                        tr("Reprojected corners (×) over detected (□): rms %1 px")
                            .arg(number(pose->rms_reprojection_px, 2)),
                        frame.display.width());
}

std::filesystem::path IntrinsicsWizard::outputFile() const {
  return cal::intrinsics_file(inputs_.calibration_directory, camera().toStdString());
}

std::string IntrinsicsWizard::solutionJson(const CalibrationSolution& solution) const {
  return cal::intrinsics_to_json(std::get<cal::IntrinsicsResult>(solution));
}

}  // namespace lapsurgie::ui::calibration
