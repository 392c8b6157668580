#pragma once
// What the three calibration wizards share: the four pages, the frames
// from a CalibrationFrameSource into a CalibrationWorker (its own thread),
// the review of the solution and the save. A subclass says what it needs,
// which session it runs, how the result reads and where it is written.

#include <QThread>
#include <QWizard>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "lapsurgie/calibration/detection.hpp"
#include "lapsurgie/ui/calibration/calibration_frame.hpp"
#include "lapsurgie/ui/calibration/calibration_pages.hpp"
#include "lapsurgie/ui/calibration/calibration_worker.hpp"

class QPainter;

namespace lapsurgie::ui::calibration {

struct WizardTexts {
  QString title;
  QString prerequisites_intro;
  QString capture_instructions;
  QString review_intro;
  CapturePage::CoverageText coverage;
  CapturePage::SolvedText solved;
};

class CalibrationWizard : public QWizard {
  Q_OBJECT

 public:
  enum PageId { kPrerequisitesPage = 0, kCapturePage = 1, kReviewPage = 2, kSavePage = 3 };
  ~CalibrationWizard() override;

  [[nodiscard]] PrerequisitesPage* prerequisitesPage() const { return prerequisites_; }
  [[nodiscard]] CapturePage* capturePage() const { return capture_; }
  [[nodiscard]] ReviewPage* reviewPage() const { return review_; }
  [[nodiscard]] SavePage* savePage() const { return save_; }
  /// The solution shown on the review page (monostate before).
  [[nodiscard]] const CalibrationSolution& reviewedSolution() const { return reviewed_; }
  /// Frames the worker has reported on (tests wait on it).
  [[nodiscard]] int analysedFrames() const { return capture_->analysedFrames(); }
  /// The file written by the last successful save ("" before).
  [[nodiscard]] QString savedPath() const { return saved_path_; }

 signals:
  /// The calibration file was written: the console should load it now.
  void saved(const QString& path);

 protected:
  CalibrationWizard(CalibrationFrameSource& source, WizardTexts texts, QWidget* parent);

  [[nodiscard]] virtual std::vector<Prerequisite> prerequisites() const = 0;
  [[nodiscard]] virtual std::unique_ptr<SessionAdapter> makeSession() const = 0;
  [[nodiscard]] virtual std::vector<ReviewRow> reviewRows(const CalibrationSolution& solution) const = 0;
  /// Over the live image on the review page (image pixels).
  virtual void paintReview(QPainter& painter, const CalibrationFrame& frame,
                           const lapsurgie::calibration::Detection& detection,
                           const CalibrationSolution& solution) const = 0;
  [[nodiscard]] virtual std::filesystem::path outputFile() const = 0;
  [[nodiscard]] virtual std::string solutionJson(const CalibrationSolution& solution) const = 0;

  /// Re-asks prerequisites() (subclasses: when a choice changes; also on each frame on page 1).
  void refreshPrerequisites();
  [[nodiscard]] const CalibrationFrameSource& source() const { return source_; }
  /// "images from <source>" met once a frame came, with a size check by `size_problem`.
  [[nodiscard]] Prerequisite imagesPrerequisite(const QString& size_problem = {}) const;

 private:
  void page_entered(int id);
  void frame_arrived(const CalibrationFramePtr& frame);
  void start_session();
  void stop_session();
  void show_analysis(const FrameAnalysis& analysis);

  CalibrationFrameSource& source_;
  PrerequisitesPage* prerequisites_;
  CapturePage* capture_;
  ReviewPage* review_;
  SavePage* save_;
  QThread thread_;
  CalibrationWorker* worker_ = nullptr;  ///< lives in thread_; deleted there
  QObject* session_receiver_ = nullptr;  ///< receives the worker's results; deleting it drops stale ones
  CalibrationSolution reviewed_;
  QString saved_path_;
  int previous_page_ = -1;
};

}  // namespace lapsurgie::ui::calibration
