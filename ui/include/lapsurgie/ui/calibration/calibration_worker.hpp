#pragma once
// Runs a calibration session (core) off the GUI thread: detection and the
// frame checks take tens of milliseconds, a solve up to a second. Only the
// newest live frame is analysed (older ones are replaced while it works);
// a capture is never dropped. Each live frame is tried on a copy of the
// session, so the wizard can say what the view would give; with
// auto-capture on, a frame the session keeps is kept. Results come back as
// signals (queued to the GUI thread).

#include <QObject>
#include <QString>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

#include "lapsurgie/calibration/results.hpp"
#include "lapsurgie/calibration/sessions.hpp"
#include "lapsurgie/ui/calibration/calibration_frame.hpp"

namespace lapsurgie::ui::calibration {

/// What a session solved to (monostate: nothing yet).
using CalibrationSolution = std::variant<std::monostate, lapsurgie::calibration::IntrinsicsResult,
                                         lapsurgie::calibration::RcmResult,
                                         lapsurgie::calibration::RegistrationResult>;

struct FrameAnalysis {
  CalibrationFramePtr frame;
  lapsurgie::calibration::FrameCheck check;
  bool added = false;  ///< went into the session (a capture, or auto-capture kept it)
  lapsurgie::calibration::SessionProgress progress;  ///< after this frame
};

struct SolveOutcome {
  CalibrationSolution solution;  ///< monostate when refused
  QString refusal;               ///< why not solved (the session's reason)
  int frames_kept = 0;           ///< when it was solved
  [[nodiscard]] bool solved() const { return !std::holds_alternative<std::monostate>(solution); }
};

/// One kind of session behind one interface (the worker thread only).
class SessionAdapter {
 public:
  virtual ~SessionAdapter() = default;
  /// Adds the frame to the session; a refusal counts in progress().
  virtual lapsurgie::calibration::FrameCheck add(const CalibrationFrame& frame, std::string name) = 0;
  /// What add() would say, leaving the session as it was unless `keep_if_kept`
  /// and the frame is kept.
  virtual lapsurgie::calibration::FrameCheck trial(const CalibrationFrame& frame, std::string name,
                                                   bool keep_if_kept) = 0;
  [[nodiscard]] virtual lapsurgie::calibration::SessionProgress progress() const = 0;
  [[nodiscard]] virtual SolveOutcome solve(lapsurgie::calibration::UnixMillis now) const = 0;
  virtual void clear() = 0;
};

class CalibrationWorker : public QObject {
  Q_OBJECT

 public:
  using Clock = std::function<lapsurgie::calibration::UnixMillis()>;
  explicit CalibrationWorker(std::unique_ptr<SessionAdapter> session, Clock clock = {});
  ~CalibrationWorker() override;

  // Any thread.
  /// A live frame: tried (and kept under auto-capture); replaces a live
  /// frame not yet started.
  void submit(CalibrationFramePtr frame);
  /// Adds the frame to the session (the Capture button).
  void capture(CalibrationFramePtr frame);
  void setAutoCapture(bool on) { auto_capture_ = on; }
  [[nodiscard]] bool autoCapture() const { return auto_capture_; }
  /// Forgets every frame kept.
  void restart();

 signals:
  void analysed(const lapsurgie::ui::calibration::FrameAnalysis& analysis);
  void solved(const lapsurgie::ui::calibration::SolveOutcome& outcome);

 private:
  void post_locked();  // mutex_ held
  void work();         // the worker's thread
  void solve_if_changed();

  std::unique_ptr<SessionAdapter> session_;
  Clock clock_;
  std::atomic<bool> auto_capture_{false};
  int added_count_ = 0;
  int solved_at_kept_ = -1;

  std::mutex mutex_;
  CalibrationFramePtr pending_live_;
  std::vector<CalibrationFramePtr> pending_captures_;
  bool restart_pending_ = false;
  bool work_posted_ = false;
};

}  // namespace lapsurgie::ui::calibration

Q_DECLARE_METATYPE(lapsurgie::ui::calibration::FrameAnalysis)
Q_DECLARE_METATYPE(lapsurgie::ui::calibration::SolveOutcome)
