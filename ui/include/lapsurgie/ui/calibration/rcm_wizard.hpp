#pragma once
// The ports (RCM) in the base frame from the trainer board's ArUco markers
// seen by the static calibration camera of known pose (core RcmSession):
// writes rcm.json.

#include <QString>
#include <array>
#include <filesystem>
#include <optional>

#include <Eigen/Geometry>

#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/calibration/image.hpp"
#include "lapsurgie/calibration/sessions.hpp"
#include "lapsurgie/ui/calibration/calibration_wizard.hpp"

namespace lapsurgie::ui::calibration {

struct RcmWizardInputs {
  /// The calibration camera's intrinsics (left eye), nullopt with the reason
  /// when there are none ("intrinsics-calibration_camera.json: missing").
  std::optional<lapsurgie::calibration::CameraIntrinsics> intrinsics;
  QString intrinsics_problem;
  /// Where the calibration camera is in the base frame (optical frame).
  std::optional<Eigen::Isometry3d> base_T_camera;
  QString camera_pose_problem;
  std::filesystem::path board_file;  ///< empty: shipped_trainer_board()
  /// The configured ports (teleop configuration), to compare with; by teleop::index_of(arm).
  std::array<std::optional<Eigen::Vector3d>, 2> nominal_base_p_rcm;
  std::filesystem::path calibration_directory;
  lapsurgie::calibration::RcmCaptureRules rules;
};

class RcmWizard : public CalibrationWizard {
  Q_OBJECT

 public:
  RcmWizard(CalibrationFrameSource& source, RcmWizardInputs inputs, QWidget* parent = nullptr);

 protected:
  [[nodiscard]] std::vector<Prerequisite> prerequisites() const override;
  [[nodiscard]] std::unique_ptr<SessionAdapter> makeSession() const override;
  [[nodiscard]] std::vector<ReviewRow> reviewRows(const CalibrationSolution& solution) const override;
  void paintReview(QPainter& painter, const CalibrationFrame& frame,
                   const lapsurgie::calibration::Detection& detection,
                   const CalibrationSolution& solution) const override;
  [[nodiscard]] std::filesystem::path outputFile() const override;
  [[nodiscard]] std::string solutionJson(const CalibrationSolution& solution) const override;

 private:
  RcmWizardInputs inputs_;
  std::optional<lapsurgie::calibration::TrainerBoardSpec> board_;
  QString board_problem_;
};

/// Why intrinsics made for one image size cannot be used on another ("" when they can).
QString intrinsics_size_problem(const std::optional<lapsurgie::calibration::CameraIntrinsics>& intrinsics,
                                const CalibrationFramePtr& frame);

}  // namespace lapsurgie::ui::calibration
