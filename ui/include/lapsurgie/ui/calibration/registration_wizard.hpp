#pragma once
// The endoscope's pose in the base frame (base_T_cam), eye-to-hand: the
// endoscope sees a ChArUco target rigid with the right instrument's tip
// while the robot reports the tip pose (core RegistrationSession): writes
// registration.json.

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

struct RegistrationWizardInputs {
  /// The endoscope's intrinsics (left eye), nullopt with the reason when there are none.
  std::optional<lapsurgie::calibration::CameraIntrinsics> intrinsics;
  QString intrinsics_problem;
  std::filesystem::path target_file;  ///< empty: shipped_charuco_board()
  /// The registration in use now, to show the change (nullopt: none).
  std::optional<Eigen::Isometry3d> current_base_T_cam;
  /// The ports (calibrated RCM), drawn through the new base_T_cam; by teleop::index_of(arm).
  std::array<std::optional<Eigen::Vector3d>, 2> base_p_rcm;
  std::filesystem::path calibration_directory;
  lapsurgie::calibration::RegistrationCaptureRules rules;
};

class RegistrationWizard : public CalibrationWizard {
  Q_OBJECT

 public:
  RegistrationWizard(CalibrationFrameSource& source, RegistrationWizardInputs inputs, QWidget* parent = nullptr);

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
  RegistrationWizardInputs inputs_;
  std::optional<lapsurgie::calibration::CharucoBoardSpec> target_;
  QString target_problem_;
};

}  // namespace lapsurgie::ui::calibration
