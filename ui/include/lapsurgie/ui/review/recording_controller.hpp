#pragma once
// The console's recording controls (docs/recording.md "Review"), added to a
// main window from outside (the window's code does not know them): File ▸
// Open recording… (a directory, opened through the application's callback)
// and a Record toggle in the File menu and in a toolbar of its own, with a
// red "REC mm:ss" indicator. It forwards to RecordingActions and polls its
// status at 4 Hz; a recording that stopped by itself (disk full) is said in
// the window's notice line.

#include <QObject>
#include <QString>
#include <functional>
#include <string>

#include "lapsurgie/ui/review/recording_actions.hpp"

class QAction;
class QLabel;
class QTimer;
class QToolBar;

namespace lapsurgie::ui {
class MainWindow;
}

namespace lapsurgie::ui::review {

class RecordingController : public QObject {
  Q_OBJECT

 public:
  static constexpr int kPollIntervalMs = 250;

  /// `actions` (not owned; null: no Record button) must outlive the
  /// controller or be detached with set_actions(nullptr) first.
  RecordingController(MainWindow& window, RecordingActions* actions,
                      std::function<void(const QString& directory)> open_recording);
  ~RecordingController() override;

  void set_actions(RecordingActions* actions);
  /// Replaces the directory dialog (tests; "" means cancelled).
  void set_directory_chooser(std::function<QString()> choose);

  [[nodiscard]] QAction* openAction() const { return open_action_; }
  [[nodiscard]] QAction* recordAction() const { return record_action_; }
  [[nodiscard]] QLabel* indicator() const { return indicator_; }
  [[nodiscard]] QToolBar* toolBar() const { return tool_bar_; }

 public slots:
  void open_recording();
  /// Reads the status and shows it (the timer calls it at 4 Hz).
  void poll();

 private:
  void record_toggled(bool on);
  void show_status(const RecordingIndicator& status);

  MainWindow& window_;
  RecordingActions* actions_;
  std::function<void(const QString&)> open_;
  std::function<QString()> choose_;
  QAction* open_action_;
  QAction* record_action_;
  QToolBar* tool_bar_;
  QLabel* indicator_;
  QTimer* timer_;
  std::string shown_reason_;  ///< the stopped_reason already in the notice
};

}  // namespace lapsurgie::ui::review
