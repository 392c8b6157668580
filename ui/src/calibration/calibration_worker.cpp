#include "lapsurgie/ui/calibration/calibration_worker.hpp"

#include <QMetaObject>
#include <QMetaType>
#include <utility>

#include "lapsurgie/calibration/calibration_files.hpp"

namespace lapsurgie::ui::calibration {

CalibrationWorker::CalibrationWorker(std::unique_ptr<SessionAdapter> session, Clock clock)
    : session_(std::move(session)), clock_(clock ? std::move(clock) : Clock(&lapsurgie::calibration::unix_millis_now)) {
  qRegisterMetaType<FrameAnalysis>();
  qRegisterMetaType<SolveOutcome>();
}

CalibrationWorker::~CalibrationWorker() = default;

void CalibrationWorker::post_locked() {
  if (work_posted_) return;
  work_posted_ = true;
  QMetaObject::invokeMethod(this, &CalibrationWorker::work, Qt::QueuedConnection);
}

void CalibrationWorker::submit(CalibrationFramePtr frame) {
  if (!frame) return;
  const std::lock_guard lock(mutex_);
  pending_live_ = std::move(frame);
  post_locked();
}

void CalibrationWorker::capture(CalibrationFramePtr frame) {
  if (!frame) return;
  const std::lock_guard lock(mutex_);
  pending_captures_.push_back(std::move(frame));
  post_locked();
}

void CalibrationWorker::restart() {
  const std::lock_guard lock(mutex_);
  restart_pending_ = true;
  pending_captures_.clear();
  post_locked();
}

void CalibrationWorker::work() {
  for (;;) {
    bool restart = false;
    CalibrationFramePtr capture;
    CalibrationFramePtr live;
    {
      const std::lock_guard lock(mutex_);
      restart = std::exchange(restart_pending_, false);
      if (!pending_captures_.empty()) {
        capture = pending_captures_.front();
        pending_captures_.erase(pending_captures_.begin());
      } else {
        live = std::exchange(pending_live_, nullptr);
      }
      if (!restart && !capture && !live) {
        work_posted_ = false;
        return;
      }
    }
    if (restart) {
      session_->clear();
      added_count_ = 0;
      solved_at_kept_ = -1;
    }
    if (capture || live) {
      FrameAnalysis analysis;
      analysis.frame = capture ? capture : live;
      std::string name = "capture " + std::to_string(added_count_ + 1);
      if (capture) {
        analysis.check = session_->add(*capture, std::move(name));
        analysis.added = true;
      } else {
        const bool keep = auto_capture_;
        analysis.check = session_->trial(*live, std::move(name), keep);
        analysis.added = keep && analysis.check.kept();
      }
      if (analysis.added) ++added_count_;
      analysis.progress = session_->progress();
      emit analysed(analysis);
    }
    solve_if_changed();
  }
}

void CalibrationWorker::solve_if_changed() {
  const int kept = session_->progress().frames_kept;
  if (kept == solved_at_kept_) return;
  solved_at_kept_ = kept;
  SolveOutcome outcome = session_->solve(clock_());
  outcome.frames_kept = kept;
  emit solved(outcome);
}

}  // namespace lapsurgie::ui::calibration
