#pragma once
// The study's trial panel (docs/study.md, "Study mode in the console"):
// who, on which platform, which trial; then either the timed page (a big
// timer started by the first touch or Start, stopped by the last ring placed
// or Stop; keys 1–6 tally the error types; the simulator's suggestions are
// confirmed or dismissed) or the by-hand page (time and counts typed in, for
// the dVRK and manual platforms). Save commits the trial to the database.

#include <QElapsedTimer>
#include <QWidget>
#include <array>
#include <memory>
#include <vector>

#include "lapsurgie/sim/task_events.hpp"
#include "lapsurgie/study/trial_recorder.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QPushButton;
class QSpinBox;
class QTabWidget;
class QTableWidget;
class QTimer;

namespace lapsurgie::devices {
class TaskEventSource;
}

namespace lapsurgie::ui::study {

class StudySession;

class TrialPanel : public QWidget {
  Q_OBJECT

 public:
  enum Page { timed_page = 0, manual_page = 1 };

  TrialPanel(StudySession& session, lapsurgie::study::TrialRecorderSettings settings, QWidget* parent = nullptr);
  ~TrialPanel() override;

  /// Polls `source` (not owned; may be null) every 50 ms on this thread,
  /// after discarding what it queued before.
  void set_task_event_source(devices::TaskEventSource* source);
  void show_page(Page page);

  [[nodiscard]] const lapsurgie::study::TrialRecorder& recorder() const { return *recorder_; }
  /// What the big timer shows, e.g. "00:12.3".
  [[nodiscard]] QString timer_text() const;
  [[nodiscard]] QString message() const;
  [[nodiscard]] int suggestion_count() const;

 public slots:
  void feed(const std::vector<lapsurgie::sim::TaskEvent>& events);
  void reload();           ///< participants from the database, then suggest_next()
  void suggest_next();     ///< platform, kind and number for the participant
  void confirm_selected();
  void dismiss_selected();
  void save();

 signals:
  void saved(const lapsurgie::study::Trial& trial);
  /// A trial began running (true) or stopped (false): the console records
  /// each trial (docs/recording.md). `label` names it: participant, platform, kind.
  void trialRunningChanged(bool running, const QString& label);

 protected:
  void keyPressEvent(QKeyEvent* event) override;

 private:
  QWidget* build_choice();
  QWidget* build_timed_page();
  QWidget* build_manual_page();
  void poll();
  void refresh();
  void new_trial();
  void show_message(const QString& text, bool error);
  [[nodiscard]] lapsurgie::study::Platform platform() const;
  [[nodiscard]] bool official() const;

  StudySession& session_;
  QElapsedTimer clock_;
  std::unique_ptr<lapsurgie::study::TrialRecorder> recorder_;
  lapsurgie::study::TrialRecorderSettings settings_;
  devices::TaskEventSource* source_ = nullptr;
  QTimer* poll_timer_;
  QTimer* tick_timer_;

  bool was_running_ = false;  ///< for trialRunningChanged
  QComboBox* participant_;
  QComboBox* platform_;
  QComboBox* kind_;
  QSpinBox* number_;
  QTabWidget* pages_;
  QLabel* timer_;
  QLabel* state_;
  QSpinBox* rings_;
  QTableWidget* tallies_;
  QLabel* weighted_;
  QListWidget* suggestions_;
  QDoubleSpinBox* manual_time_;
  std::array<QSpinBox*, 6> manual_counts_{};
  QLabel* manual_weighted_;
  QLabel* message_;
};

}  // namespace lapsurgie::ui::study
