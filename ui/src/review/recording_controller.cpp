#include "lapsurgie/ui/review/recording_controller.hpp"

#include <QAction>
#include <QFileDialog>
#include <QLabel>
#include <QMenu>
#include <QSignalBlocker>
#include <QTimer>
#include <QToolBar>
#include <cmath>

#include "lapsurgie/ui/main_window.hpp"

namespace lapsurgie::ui::review {

RecordingActions::~RecordingActions() = default;

RecordingController::RecordingController(MainWindow& window, RecordingActions* actions,
                                         std::function<void(const QString&)> open_recording)
    : QObject(&window),
      window_(window),
      actions_(actions),
      open_(std::move(open_recording)),
      timer_(new QTimer(this)) {
  setObjectName(QStringLiteral("recordingController"));
  open_action_ = new QAction(tr("Open &recording…"), this);
  open_action_->setObjectName(QStringLiteral("openRecordingAction"));
  open_action_->setToolTip(tr("Review a recording directory: plots, events and video on one timeline"));
  connect(open_action_, &QAction::triggered, this, &RecordingController::open_recording);
  record_action_ = new QAction(tr("Record"), this);
  record_action_->setObjectName(QStringLiteral("recordAction"));
  record_action_->setCheckable(true);
  record_action_->setToolTip(tr("Record the session (topics, telemetry, journal, video) into a new directory"));
  connect(record_action_, &QAction::toggled, this, &RecordingController::record_toggled);

  // Into the File menu, before Settings… (the main window's own entries stay as they are).
  if (auto* file = window.findChild<QMenu*>(QStringLiteral("fileMenu"))) {
    QAction* before = window.findChild<QAction*>(QStringLiteral("settingsAction"));
    file->insertAction(before, open_action_);
    file->insertAction(before, record_action_);
    file->insertSeparator(before);
  }
  tool_bar_ = new QToolBar(tr("Recording"), &window);
  tool_bar_->setObjectName(QStringLiteral("recordingToolBar"));
  tool_bar_->addAction(record_action_);
  indicator_ = new QLabel(tool_bar_);
  indicator_->setObjectName(QStringLiteral("recordingIndicator"));
  indicator_->setStyleSheet(
      QStringLiteral("QLabel { background: #c01c28; color: white; font-weight: bold; padding: 2px 6px; }"));
  indicator_->hide();
  tool_bar_->addWidget(indicator_);
  window.addToolBar(Qt::TopToolBarArea, tool_bar_);

  timer_->setInterval(kPollIntervalMs);
  connect(timer_, &QTimer::timeout, this, &RecordingController::poll);
  set_actions(actions);
}

RecordingController::~RecordingController() = default;

void RecordingController::set_actions(RecordingActions* actions) {
  actions_ = actions;
  record_action_->setEnabled(actions_ != nullptr);
  if (actions_) {
    timer_->start();
    poll();
  } else {
    timer_->stop();
    show_status(RecordingIndicator{});
  }
}

void RecordingController::set_directory_chooser(std::function<QString()> choose) { choose_ = std::move(choose); }

void RecordingController::open_recording() {
  const QString directory = choose_ ? choose_()
                                    : QFileDialog::getExistingDirectory(&window_, tr("Open a recording directory"));
  if (directory.isEmpty()) return;
  if (open_) open_(directory);
}

void RecordingController::record_toggled(bool on) {
  if (!actions_) return;
  if (on) {
    if (auto started = actions_->start_recording(); !started) {
      window_.show_notice(tr("Recording not started: %1").arg(QString::fromStdString(started.error().message)), true);
    }
  } else {
    actions_->stop_recording();
  }
  poll();
}

void RecordingController::poll() {
  if (actions_) show_status(actions_->status());
}

void RecordingController::show_status(const RecordingIndicator& status) {
  {
    const QSignalBlocker blocker(record_action_);
    record_action_->setChecked(status.recording);
  }
  record_action_->setText(status.recording ? tr("Stop recording") : tr("Record"));
  const auto seconds = static_cast<long long>(std::floor(std::max(0.0, status.seconds)));
  indicator_->setText(QStringLiteral("REC %1:%2")
                          .arg(seconds / 60, 2, 10, QLatin1Char('0'))
                          .arg(seconds % 60, 2, 10, QLatin1Char('0')));
  indicator_->setToolTip(tr("%1 — %2 messages").arg(QString::fromStdString(status.directory)).arg(status.messages));
  indicator_->setVisible(status.recording);
  if (status.recording) {
    shown_reason_.clear();  // a later stop by itself is news again
  } else if (!status.stopped_reason.empty() && status.stopped_reason != shown_reason_) {
    shown_reason_ = status.stopped_reason;
    window_.show_notice(tr("Recording stopped: %1").arg(QString::fromStdString(status.stopped_reason)), true);
  }
}

}  // namespace lapsurgie::ui::review
