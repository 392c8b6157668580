#include "lapsurgie/ui/calibration/calibration_wizard.hpp"

#include <QAbstractButton>
#include <utility>

#include "lapsurgie/calibration/calibration_files.hpp"

namespace lapsurgie::ui::calibration {

CalibrationWizard::CalibrationWizard(CalibrationFrameSource& source, WizardTexts texts, QWidget* parent)
    : QWizard(parent),
      source_(source),
      prerequisites_(new PrerequisitesPage(texts.prerequisites_intro, this)),
      capture_(new CapturePage(texts.capture_instructions, std::move(texts.coverage), std::move(texts.solved), this)),
      review_(new ReviewPage(texts.review_intro, this)),
      save_(new SavePage(this)) {
  setWindowTitle(texts.title);
  setWizardStyle(QWizard::ClassicStyle);
  setOption(QWizard::NoBackButtonOnStartPage);
  setPage(kPrerequisitesPage, prerequisites_);
  setPage(kCapturePage, capture_);
  setPage(kReviewPage, review_);
  setPage(kSavePage, save_);
  setStartId(kPrerequisitesPage);
  resize(1000, 720);
  thread_.setObjectName(QStringLiteral("calibration worker"));

  connect(&source_, &CalibrationFrameSource::frameArrived, this, &CalibrationWizard::frame_arrived);
  connect(this, &QWizard::currentIdChanged, this, &CalibrationWizard::page_entered);
  connect(capture_, &CapturePage::captureRequested, this, [this] {
    if (worker_ != nullptr) worker_->capture(source_.latest());
  });
  connect(capture_, &CapturePage::autoCaptureChanged, this, [this](bool on) {
    if (worker_ != nullptr) worker_->setAutoCapture(on && currentId() == kCapturePage);
  });
  connect(capture_, &CapturePage::restartRequested, this, [this] {
    if (worker_ == nullptr) return;
    worker_->restart();
    capture_->reset();
  });
  connect(save_, &SavePage::saved, this, [this](const QString& path) {
    saved_path_ = path;
    emit saved(path);
  });
}

CalibrationWizard::~CalibrationWizard() {
  stop_session();
  thread_.quit();
  thread_.wait();
}

void CalibrationWizard::refreshPrerequisites() { prerequisites_->setPrerequisites(prerequisites()); }

Prerequisite CalibrationWizard::imagesPrerequisite(const QString& size_problem) const {
  Prerequisite images{tr("Images from %1").arg(source_.label().isEmpty() ? tr("the camera") : source_.label()), {}};
  if (!source_.latest()) {
    images.problem = tr("no image received yet: is the camera streaming?");
  } else {
    images.problem = size_problem;
  }
  return images;
}

void CalibrationWizard::frame_arrived(const CalibrationFramePtr& frame) {
  const int page = currentId();
  if (page == kPrerequisitesPage || page == -1) refreshPrerequisites();
  if ((page == kCapturePage || page == kReviewPage) && worker_ != nullptr) worker_->submit(frame);
}

void CalibrationWizard::start_session() {
  stop_session();
  capture_->reset();
  worker_ = new CalibrationWorker(makeSession());
  worker_->setAutoCapture(capture_->autoCapture());
  worker_->moveToThread(&thread_);
  session_receiver_ = new QObject(this);
  connect(worker_, &CalibrationWorker::analysed, session_receiver_,
          [this](const FrameAnalysis& analysis) { show_analysis(analysis); });
  connect(worker_, &CalibrationWorker::solved, session_receiver_,
          [this](const SolveOutcome& outcome) { capture_->showSolve(outcome); });
  if (!thread_.isRunning()) thread_.start();
  if (source_.latest()) worker_->submit(source_.latest());
}

void CalibrationWizard::stop_session() {
  // Results already queued for the old session die with their receiver.
  delete session_receiver_;
  session_receiver_ = nullptr;
  if (worker_ != nullptr) {
    worker_->setAutoCapture(false);
    worker_->deleteLater();  // in its thread, after the work it is doing
    worker_ = nullptr;
  }
}

void CalibrationWizard::show_analysis(const FrameAnalysis& analysis) {
  capture_->showAnalysis(analysis);
  if (currentId() != kReviewPage || !analysis.frame) return;
  review_->view()->setFrame(analysis.frame);
  review_->view()->setOverlay([this, frame = analysis.frame, detection = analysis.check.detection](QPainter& painter) {
    paintReview(painter, *frame, detection, reviewed_);
  });
}

void CalibrationWizard::page_entered(int id) {
  const int previous = std::exchange(previous_page_, id);
  if (worker_ != nullptr) worker_->setAutoCapture(id == kCapturePage && capture_->autoCapture());
  switch (id) {
    case kPrerequisitesPage:
      refreshPrerequisites();
      break;
    case kCapturePage:
      // A new session whenever the inputs may have changed (coming from page 1).
      if (previous == kPrerequisitesPage || worker_ == nullptr) start_session();
      break;
    case kReviewPage:
      reviewed_ = capture_->lastSolve().solution;
      review_->setRows(reviewRows(reviewed_));
      review_->view()->setFrame(source_.latest());
      review_->view()->setOverlay({});
      if (source_.latest() && worker_ != nullptr) worker_->submit(source_.latest());
      break;
    case kSavePage: {
      const std::filesystem::path file = outputFile();
      save_->prepare(file, [this, file]() -> Expected<std::filesystem::path> {
        return lapsurgie::calibration::write_calibration_file(file, solutionJson(reviewed_));
      });
      break;
    }
    default:
      break;
  }
}

}  // namespace lapsurgie::ui::calibration
