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

  /// Shows the window on its screen (docs/gui.md): with the saved geometry
  /// and dock layout ("window/…" in QSettings) when that geometry fits one of
  /// the current screens, otherwise maximised there with the default layout.
  void present();
  /// Window geometry and dock layout from QSettings; false (nothing
  /// changed) when none is saved or the saved geometry fits no screen now.
  bool restore_layout();
  void save_layout() const;
  /// View ▸ Reset layout: every dock where it started, sized for the screen.
  void reset_layout();
  /// The default sizes for the window's screen: the docks as narrow as their
  /// contents allow (a share of the width at most), the centre split into
  /// picture (at the eyes' aspect where the height allows), arms and plots (≥ ⅓).
  void apply_default_sizes();
  /// On a narrow screen (a laptop) the left column's docks join the right
  /// column's tabs, Controls in front: the centre keeps its width.
  void arrange_for_screen();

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
  QWidget* video_preview_barrier_ = nullptr;  ///< the preview's place in the centre
  QLabel* notice_;
  QMenu* view_menu_ = nullptr;
  QByteArray default_state_;  ///< the docks as attach_console() arranged them
};

}  // namespace lapsurgie::ui
