#pragma once
// The console's main window. It only assembles: panels in dock widgets, the
// menus and the status bar. Panels and their controllers hold the logic.

#include <QMainWindow>

class QDockWidget;

namespace lapsurgie::ui {

class InstrumentPanel;
class InstrumentPanelController;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(InstrumentPanelController& instrument, QWidget* parent = nullptr);

  /// Puts `panel` into a dock widget named `object_name` (later panels: arms,
  /// link, events, controls, plots) and lists it in View.
  QDockWidget* dock_panel(QWidget* panel, const QString& title, const QString& object_name,
                          Qt::DockWidgetArea area);

  [[nodiscard]] InstrumentPanel* instrument_panel() const { return instrument_panel_; }

 private:
  void build_menus();
  void show_about();

  InstrumentPanel* instrument_panel_;
  QMenu* view_menu_ = nullptr;
};

}  // namespace lapsurgie::ui
