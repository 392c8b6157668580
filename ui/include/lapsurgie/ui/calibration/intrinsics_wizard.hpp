#pragma once
// Camera intrinsics from a ChArUco board moved in front of the camera
// (core IntrinsicsSession): writes intrinsics-<camera>.json.

#include <QString>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/calibration/boards.hpp"
#include "lapsurgie/calibration/sessions.hpp"
#include "lapsurgie/ui/calibration/calibration_wizard.hpp"

class QComboBox;

namespace lapsurgie::ui::calibration {

struct IntrinsicsWizardInputs {
  /// The camera being calibrated ("endoscope", "calibration_camera"); empty:
  /// the technician chooses among `cameras` on the first page.
  std::string camera;
  std::vector<std::string> cameras{"endoscope", "calibration_camera"};
  std::filesystem::path board_file;             ///< empty: shipped_charuco_board()
  std::filesystem::path calibration_directory;  ///< where intrinsics-<camera>.json goes
  lapsurgie::calibration::IntrinsicsRules rules;
};

class IntrinsicsWizard : public CalibrationWizard {
  Q_OBJECT

 public:
  IntrinsicsWizard(CalibrationFrameSource& source, IntrinsicsWizardInputs inputs, QWidget* parent = nullptr);

  /// The camera chosen ("" while none is).
  [[nodiscard]] QString camera() const;

 signals:
  /// The technician chose a camera: the console should feed its images.
  void cameraChosen(const QString& camera);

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
  IntrinsicsWizardInputs inputs_;
  std::optional<lapsurgie::calibration::CharucoBoardSpec> board_;
  QString board_problem_;
  QComboBox* camera_choice_ = nullptr;
};

}  // namespace lapsurgie::ui::calibration
