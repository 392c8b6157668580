#include "lapsurgie/ui/main_window.hpp"

#include <QAction>
#include <QDockWidget>
#include <QMenuBar>
#include <QScrollArea>
#include <QStatusBar>

#include "lapsurgie/ui/about_dialog.hpp"
#include "lapsurgie/ui/instrument_panel.hpp"

namespace lapsurgie::ui {
namespace {

// Panels keep their natural layout and scroll when the dock is smaller.
QScrollArea* scrollable(QWidget* panel) {
  auto* area = new QScrollArea;
  area->setObjectName(panel->objectName() + QStringLiteral("Scroll"));
  area->setWidget(panel);
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  return area;
}

}  // namespace

MainWindow::MainWindow(InstrumentPanelController& instrument, QWidget* parent)
    : QMainWindow(parent), instrument_panel_(new InstrumentPanel(instrument, this)) {
  setObjectName(QStringLiteral("mainWindow"));
  setWindowTitle(tr("LapSurgie Console"));
  // Docks only, no central widget yet: the stereo view takes the centre later.
  setDockNestingEnabled(true);
  build_menus();
  dock_panel(scrollable(instrument_panel_), tr("Instrument"), QStringLiteral("instrumentDock"),
             Qt::LeftDockWidgetArea);

  statusBar()->setObjectName(QStringLiteral("statusBar"));
  connect(instrument_panel_, &InstrumentPanel::status_message, statusBar(),
          [this](const QString& text) { statusBar()->showMessage(text); });
  statusBar()->showMessage(tr("Ready"));
}

QDockWidget* MainWindow::dock_panel(QWidget* panel, const QString& title,
                                    const QString& object_name, Qt::DockWidgetArea area) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(object_name);  // also the key saveState() stores the layout under
  dock->setWidget(panel);
  addDockWidget(area, dock);
  view_menu_->addAction(dock->toggleViewAction());
  return dock;
}

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->setObjectName(QStringLiteral("fileMenu"));
  QAction* open_profile = file->addAction(tr("&Open instrument profile…"));
  open_profile->setObjectName(QStringLiteral("openProfileAction"));
  open_profile->setShortcut(QKeySequence::Open);
  connect(open_profile, &QAction::triggered, instrument_panel_,
          &InstrumentPanel::choose_profile_file);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"));
  quit->setObjectName(QStringLiteral("quitAction"));
  quit->setShortcut(QKeySequence::Quit);
  connect(quit, &QAction::triggered, this, &QWidget::close);

  view_menu_ = menuBar()->addMenu(tr("&View"));
  view_menu_->setObjectName(QStringLiteral("viewMenu"));

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->setObjectName(QStringLiteral("helpMenu"));
  QAction* about = help->addAction(tr("&About LapSurgie Console"));
  about->setObjectName(QStringLiteral("aboutAction"));
  connect(about, &QAction::triggered, this, &MainWindow::show_about);
}

void MainWindow::show_about() {
  auto* dialog = new AboutDialog(this);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  dialog->open();
}

}  // namespace lapsurgie::ui
