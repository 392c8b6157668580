#pragma once
// The console's main window. It only assembles: the operator's panels (the
// video preview, the arms and the plots in the centre, controls, link, robot, events and the
// master pad in docks), the technician's instrument panel, menus, a notice line and the
// status bar. Panels and their controllers hold the logic; the layout is
// kept in QSettings.

#include <QMainWindow>

class QDockWidget;
class QLabel;
class QSplitter;

namespace lapsurgie::ui {

class ConsolePanels;
class InstrumentPanel;
class InstrumentPanelController;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(InstrumentPanelController& instrument, QWidget* parent = nullptr);

  /// Puts `panel` into a dock widget named `object_name` and lists it in View.
  QDockWidget* dock_panel(QWidget* panel, const QString& title, const QString& object_name,
                          Qt::DockWidgetArea area);

  /// Docks the panels of a running session (once).
  void attach_console(ConsolePanels& panels);
  /// Puts the video preview at the top of the centre (once).
  void attach_video(QWidget* preview);
  /// A line above the panels that says what the console runs with, or what
  /// is missing; `warning` shows it as such (text and colour).
  void show_notice(const QString& text, bool warning);
  [[nodiscard]] QString notice() const;

  /// Window geometry and dock layout from / to QSettings ("window/…").
  void restore_layout();
  void save_layout() const;

  [[nodiscard]] InstrumentPanel* instrument_panel() const { return instrument_panel_; }
  [[nodiscard]] ConsolePanels* console_panels() const { return console_panels_; }

 signals:
  /// File → Settings…: the application opens the dialog (it owns the files).
  void settingsRequested();
  /// Calibration ▸ …: the application opens the wizard (it owns the cameras and files).
  void intrinsicsCalibrationRequested();
  void rcmCalibrationRequested();
  void registrationRequested();

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void build_menus();
  QSplitter* centre_splitter();
  void show_about();

  InstrumentPanel* instrument_panel_;
  ConsolePanels* console_panels_ = nullptr;
  QSplitter* centre_splitter_ = nullptr;
  QWidget* video_preview_ = nullptr;
  QLabel* notice_;
  QMenu* view_menu_ = nullptr;
};

}  // namespace lapsurgie::ui
