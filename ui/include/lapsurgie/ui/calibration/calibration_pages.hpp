#pragma once
// The four pages every calibration wizard shows: what you need, capture,
// review, save. They present and forward; the wizard fills them from the
// session's results (object names in quotes, for tests and style sheets).

#include <QString>
#include <QWizardPage>
#include <filesystem>
#include <functional>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/ui/calibration/calibration_image_view.hpp"
#include "lapsurgie/ui/calibration/calibration_worker.hpp"

class QCheckBox;
class QFormLayout;
class QLabel;
class QProgressBar;
class QPushButton;
class QVBoxLayout;

namespace lapsurgie::ui::calibration {

/// One thing the calibration needs; `problem` says why it is missing ("" when met).
struct Prerequisite {
  QString what;
  QString problem;
};

/// Page 1: the list ("prerequisitesList"), the first problem prominently
/// ("prerequisitesProblem"); Next only when every one is met.
class PrerequisitesPage : public QWizardPage {
  Q_OBJECT

 public:
  explicit PrerequisitesPage(const QString& intro, QWidget* parent = nullptr);
  void setPrerequisites(std::vector<Prerequisite> prerequisites);
  /// A control of the wizard's own (the camera choice), under the intro.
  void addControl(const QString& label, QWidget* control);
  [[nodiscard]] bool isComplete() const override;
  [[nodiscard]] QString listText() const;
  [[nodiscard]] QString problemText() const;

 private:
  std::vector<Prerequisite> prerequisites_;
  QFormLayout* controls_ = nullptr;
  QLabel* list_ = nullptr;
  QLabel* problem_ = nullptr;
};

/// Page 2: the live view with what was detected ("captureView"), Capture
/// ("captureButton"), Auto-capture ("autoCaptureCheck"), Start over
/// ("restartButton"), progress ("captureProgress", "coverageBar" +
/// "coverageLabel"), the last refusal ("refusalLabel"), what this view would
/// give ("liveVerdict") and the solve ("solveStatus"). Next when solved.
class CapturePage : public QWizardPage {
  Q_OBJECT

 public:
  /// Coverage as the bar's 0–1 value and its words ("image covered 42 % of 50 %").
  using CoverageText = std::function<QString(const lapsurgie::calibration::SessionProgress&)>;
  /// One line saying what a solve gave ("rms 0.21 px").
  using SolvedText = std::function<QString(const CalibrationSolution&)>;

  CapturePage(const QString& instructions, CoverageText coverage_text, SolvedText solved_text,
              QWidget* parent = nullptr);

  [[nodiscard]] bool isComplete() const override;
  [[nodiscard]] bool autoCapture() const;
  [[nodiscard]] CalibrationImageView* view() const { return view_; }
  [[nodiscard]] const SolveOutcome& lastSolve() const { return last_solve_; }
  [[nodiscard]] const lapsurgie::calibration::SessionProgress& progress() const { return progress_; }
  [[nodiscard]] int analysedFrames() const { return analysed_; }

 public slots:
  void showAnalysis(const lapsurgie::ui::calibration::FrameAnalysis& analysis);
  void showSolve(const lapsurgie::ui::calibration::SolveOutcome& outcome);
  /// Back to nothing captured (the session was restarted).
  void reset();

 signals:
  void captureRequested();
  void autoCaptureChanged(bool on);
  void restartRequested();

 private:
  CoverageText coverage_text_;
  SolvedText solved_text_;
  CalibrationImageView* view_ = nullptr;
  QPushButton* capture_ = nullptr;
  QCheckBox* auto_capture_ = nullptr;
  QLabel* progress_label_ = nullptr;
  QProgressBar* coverage_bar_ = nullptr;
  QLabel* coverage_label_ = nullptr;
  QLabel* refusal_ = nullptr;
  QLabel* live_verdict_ = nullptr;
  QLabel* solve_status_ = nullptr;
  lapsurgie::calibration::SessionProgress progress_;
  SolveOutcome last_solve_;
  int analysed_ = 0;
};

/// One number of the review: `key` names its label ("review_<key>").
struct ReviewRow {
  QString key;
  QString label;
  QString value;
};

/// Page 3: the numbers ("reviewNumbers" holds the "review_<key>" labels)
/// and the live image with the result drawn over it ("reviewView").
class ReviewPage : public QWizardPage {
  Q_OBJECT

 public:
  explicit ReviewPage(const QString& intro, QWidget* parent = nullptr);
  void setRows(const std::vector<ReviewRow>& rows);
  [[nodiscard]] QString value(const QString& key) const;
  [[nodiscard]] CalibrationImageView* view() const { return view_; }

 private:
  QFormLayout* numbers_ = nullptr;
  CalibrationImageView* view_ = nullptr;
};

/// Page 4: where the file goes ("savePath"), Save ("saveButton"), what
/// happened ("saveStatus"). Finish after a successful save.
class SavePage : public QWizardPage {
  Q_OBJECT

 public:
  using Save = std::function<Expected<std::filesystem::path>()>;
  explicit SavePage(QWidget* parent = nullptr);
  /// The file the save will write and how (called when the page is entered).
  void prepare(const std::filesystem::path& file, Save save);
  [[nodiscard]] bool isComplete() const override { return saved_; }
  [[nodiscard]] QString statusText() const;

 signals:
  void saved(const QString& path);

 private:
  void save();

  Save save_;
  bool saved_ = false;
  QLabel* path_ = nullptr;
  QPushButton* save_button_ = nullptr;
  QLabel* status_ = nullptr;
};

}  // namespace lapsurgie::ui::calibration
