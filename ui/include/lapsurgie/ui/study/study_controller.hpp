#pragma once
// The console's Study menu and the windows behind it (docs/study.md, "Study
// mode in the console"): it owns the open study database and opens the trial
// panel, the questionnaire, the statistics and the CSV import and export.
// The main window only adds its menu.

#include <QObject>
#include <QPointer>
#include <filesystem>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/study/trial_recorder.hpp"

class QDialog;
class QMenu;
class QWidget;

namespace lapsurgie::devices {
class TaskEventSource;
}

namespace lapsurgie::ui::study {

class StatisticsWindow;
class StudySession;
class TrialPanel;

class StudyController : public QObject {
  Q_OBJECT

 public:
  /// `window` parents the menu and the dialogs.
  explicit StudyController(QWidget* window);
  ~StudyController() override;

  [[nodiscard]] QMenu* menu() const { return menu_; }
  [[nodiscard]] StudySession& session() { return *session_; }

  Expected<void> open_database(const std::filesystem::path& file);
  /// Where the trial panel takes its task events from (not owned; may be null).
  void set_task_event_source(devices::TaskEventSource* source);
  /// The rings and targets of the task (before the trial panel first opens).
  void set_trial_settings(const lapsurgie::study::TrialRecorderSettings& settings);
  /// The trial panel, created on first use (in its own window).
  TrialPanel& trial_panel();

 public slots:
  void choose_database();
  void new_participant();
  void run_trial();
  void enter_trial_by_hand();
  void questionnaire();
  void statistics();
  void import_csv();
  void export_csv();

 private:
  void warn(const QString& title, const QString& text);
  bool require_database();

  QWidget* window_;
  StudySession* session_;
  QMenu* menu_;
  lapsurgie::study::TrialRecorderSettings trial_settings_;
  devices::TaskEventSource* source_ = nullptr;
  QPointer<QDialog> trial_window_;
  TrialPanel* trial_panel_ = nullptr;
  QPointer<StatisticsWindow> statistics_window_;
};

}  // namespace lapsurgie::ui::study
