#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <utility>

#include "lapsurgie/ui/calibration/calibration_pages.hpp"
#include "overlay_painting.hpp"

namespace lapsurgie::ui::calibration {

namespace {

QLabel* wrapped_label(const QString& name, QWidget* parent) {
  auto* label = new QLabel(parent);
  label->setObjectName(name);
  label->setWordWrap(true);
  label->setTextFormat(Qt::PlainText);
  return label;
}

}  // namespace

CapturePage::CapturePage(const QString& instructions, CoverageText coverage_text, SolvedText solved_text,
                         QWidget* parent)
    : QWizardPage(parent), coverage_text_(std::move(coverage_text)), solved_text_(std::move(solved_text)) {
  setObjectName(QStringLiteral("capturePage"));
  setTitle(tr("Capture"));
  setSubTitle(instructions);

  view_ = new CalibrationImageView(this);
  view_->setObjectName(QStringLiteral("captureView"));

  capture_ = new QPushButton(tr("&Capture"), this);
  capture_->setObjectName(QStringLiteral("captureButton"));
  capture_->setToolTip(tr("Check this image and keep it if it is good"));
  auto_capture_ = new QCheckBox(tr("&Auto-capture"), this);
  auto_capture_->setObjectName(QStringLiteral("autoCaptureCheck"));
  auto_capture_->setToolTip(tr("Keep every image the calibration would keep, as it arrives"));
  auto* restart = new QPushButton(tr("Start &over"), this);
  restart->setObjectName(QStringLiteral("restartButton"));
  connect(capture_, &QPushButton::clicked, this, &CapturePage::captureRequested);
  connect(auto_capture_, &QCheckBox::toggled, this, &CapturePage::autoCaptureChanged);
  connect(restart, &QPushButton::clicked, this, &CapturePage::restartRequested);

  progress_label_ = wrapped_label(QStringLiteral("captureProgress"), this);
  coverage_bar_ = new QProgressBar(this);
  coverage_bar_->setObjectName(QStringLiteral("coverageBar"));
  coverage_bar_->setRange(0, 100);
  coverage_label_ = wrapped_label(QStringLiteral("coverageLabel"), this);
  live_verdict_ = wrapped_label(QStringLiteral("liveVerdict"), this);
  refusal_ = wrapped_label(QStringLiteral("refusalLabel"), this);
  refusal_->setStyleSheet(QStringLiteral("color: #c62828; font-weight: bold; font-size: 120%;"));
  solve_status_ = wrapped_label(QStringLiteral("solveStatus"), this);
  solve_status_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  auto* buttons = new QHBoxLayout;
  buttons->addWidget(capture_);
  buttons->addWidget(auto_capture_);
  buttons->addStretch();
  buttons->addWidget(restart);
  auto* coverage = new QHBoxLayout;
  coverage->addWidget(coverage_bar_, 1);
  coverage->addWidget(coverage_label_, 1);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(view_, 1);
  layout->addLayout(buttons);
  layout->addWidget(progress_label_);
  layout->addLayout(coverage);
  layout->addWidget(live_verdict_);
  layout->addWidget(refusal_);
  layout->addWidget(solve_status_);
  reset();
}

bool CapturePage::isComplete() const { return last_solve_.solved(); }

bool CapturePage::autoCapture() const { return auto_capture_->isChecked(); }

void CapturePage::reset() {
  progress_ = {};
  last_solve_ = {};
  progress_label_->setText(tr("No image kept yet."));
  coverage_bar_->setValue(0);
  coverage_label_->clear();
  refusal_->clear();
  live_verdict_->clear();
  solve_status_->setText(tr("Not solved yet."));
  view_->setOverlay({});
  emit completeChanged();
}

void CapturePage::showAnalysis(const FrameAnalysis& analysis) {
  ++analysed_;
  progress_ = analysis.progress;
  const auto detection = analysis.check.detection;
  view_->setFrame(analysis.frame);
  view_->setOverlay([detection](QPainter& painter) { detail::paint_detection(painter, detection); });

  progress_label_->setText(tr("Images kept: %1 of %2 needed · refused: %3")
                               .arg(progress_.frames_kept)
                               .arg(progress_.frames_needed)
                               .arg(progress_.frames_refused));
  coverage_bar_->setValue(static_cast<int>(std::lround(100.0 * std::clamp(progress_.coverage, 0.0, 1.0))));
  coverage_label_->setText(coverage_text_(progress_));
  const QString reason = QString::fromStdString(analysis.check.reason);
  if (analysis.added) {
    live_verdict_->setText(analysis.check.kept() ? tr("Kept this image.") : tr("Refused this image: %1").arg(reason));
  } else {
    live_verdict_->setText(analysis.check.kept() ? tr("This view would be kept.")
                                                 : tr("This view would be refused: %1").arg(reason));
  }
  refusal_->setText(progress_.last_reason.empty()
                        ? QString()
                        : tr("Last refusal: %1").arg(QString::fromStdString(progress_.last_reason)));
}

void CapturePage::showSolve(const SolveOutcome& outcome) {
  const bool was_complete = isComplete();
  last_solve_ = outcome;
  if (outcome.solved()) {
    solve_status_->setStyleSheet(QStringLiteral("color: #2e7d32; font-weight: bold;"));
    solve_status_->setText(tr("Solved from %1 images: %2 — Next to review.")
                               .arg(outcome.frames_kept)
                               .arg(solved_text_(outcome.solution)));
  } else {
    solve_status_->setStyleSheet(QStringLiteral("color: #c62828;"));
    solve_status_->setText(tr("Not solved: %1").arg(outcome.refusal));
  }
  if (was_complete != isComplete()) emit completeChanged();
}

}  // namespace lapsurgie::ui::calibration
