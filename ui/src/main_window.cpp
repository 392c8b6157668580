#include "lapsurgie/ui/main_window.hpp"

#include <QAction>
#include <QCloseEvent>
#include <QDockWidget>
#include <QEvent>
#include <QLabel>
#include <QMenuBar>
#include <QScrollArea>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QStyle>
#include <QVBoxLayout>

#include "lapsurgie/ui/about_dialog.hpp"
#include "lapsurgie/ui/arms_panel.hpp"
#include "lapsurgie/ui/console_panels.hpp"
#include "lapsurgie/ui/controls_panel.hpp"
#include "lapsurgie/ui/events_panel.hpp"
#include "lapsurgie/ui/instrument_panel.hpp"
#include "lapsurgie/ui/link_panel.hpp"
#include "lapsurgie/ui/master_pad.hpp"
#include "lapsurgie/ui/plots_panel.hpp"
#include "lapsurgie/ui/robot_panel.hpp"
#include "lapsurgie/ui/study/study_controller.hpp"

namespace lapsurgie::ui {
namespace {

// Panels keep their natural layout and scroll up and down when the dock is
// shorter. An operator's panel is never narrower than its contents (a
// sideways scroll hides text); the technician's may be.
enum class Width { fits_contents, may_scroll };
QScrollArea* scrollable(QWidget* panel, Width width = Width::fits_contents) {
  auto* area = new QScrollArea;
  area->setObjectName(panel->objectName() + QStringLiteral("Scroll"));
  area->setWidget(panel);
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  if (width == Width::fits_contents) {
    area->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    area->setMinimumWidth(panel->minimumSizeHint().width() +
                          area->style()->pixelMetric(QStyle::PM_ScrollBarExtent) + 2);
  }
  return area;
}

// Holds one panel and stops the relayout of the whole window that Qt starts
// whenever a label in it changes its text (the figures change at 4–30 Hz):
// the panel lays itself out again inside, and the window only when the
// panel's minimum size or size policy changed. Without a layout of its own,
// the panel's layout requests reach this widget as events.
class RelayoutBarrier : public QWidget {
 public:
  explicit RelayoutBarrier(QWidget* panel) : panel_(panel) {
    setObjectName(panel->objectName() + QStringLiteral("Barrier"));
    const bool hidden = panel->isHidden() && panel->testAttribute(Qt::WA_WState_ExplicitShowHide);
    panel->setParent(this);
    panel->setVisible(!hidden);  // reparenting hides
    note_constraints();
  }

  [[nodiscard]] QSize sizeHint() const override { return QWidgetItem(panel_).sizeHint(); }
  [[nodiscard]] QSize minimumSizeHint() const override { return minimum_; }

 protected:
  bool event(QEvent* event) override {
    if (event->type() == QEvent::LayoutRequest && note_constraints()) updateGeometry();
    return QWidget::event(event);
  }
  void resizeEvent(QResizeEvent* /*event*/) override { panel_->setGeometry(rect()); }

 private:
  /// True when what the window's layout uses changed.
  bool note_constraints() {
    const QWidgetItem item(panel_);
    const QSize minimum = item.minimumSize();
    const QSize maximum = item.maximumSize();
    const QSizePolicy policy = panel_->sizePolicy();
    if (minimum == minimum_ && maximum == maximum_ && policy == sizePolicy()) return false;
    minimum_ = minimum;
    maximum_ = maximum;
    setSizePolicy(policy);
    setMaximumSize(maximum);
    return true;
  }

  QWidget* panel_;
  QSize minimum_;
  QSize maximum_;
};

}  // namespace

MainWindow::MainWindow(InstrumentPanelController& instrument, QWidget* parent)
    : QMainWindow(parent), instrument_panel_(new InstrumentPanel(instrument, this)), notice_(new QLabel(this)) {
  setObjectName(QStringLiteral("mainWindow"));
  setWindowTitle(tr("LapSurgie Console"));
  setDockNestingEnabled(true);
  build_menus();

  notice_->setObjectName(QStringLiteral("noticeLabel"));
  notice_->setWordWrap(true);
  notice_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  notice_->setMargin(6);
  notice_->hide();
  auto* centre = new QWidget(this);
  centre->setObjectName(QStringLiteral("centre"));
  auto* centre_layout = new QVBoxLayout(centre);
  centre_layout->setContentsMargins(0, 0, 0, 0);
  centre_layout->addWidget(notice_);
  centre_layout->addStretch(1);
  setCentralWidget(centre);

  dock_panel(scrollable(instrument_panel_, Width::may_scroll), tr("Instrument"), QStringLiteral("instrumentDock"),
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

QSplitter* MainWindow::centre_splitter() {
  if (centre_splitter_) return centre_splitter_;
  centre_splitter_ = new QSplitter(Qt::Vertical, centralWidget());
  centre_splitter_->setObjectName(QStringLiteral("centreSplitter"));
  auto* centre_layout = static_cast<QVBoxLayout*>(centralWidget()->layout());
  centre_layout->insertWidget(1, centre_splitter_, 1);
  centre_layout->removeItem(centre_layout->itemAt(2));  // the stretch: the splitter takes the room
  return centre_splitter_;
}

void MainWindow::attach_video(QWidget* preview) {
  if (video_preview_) return;
  video_preview_ = preview;
  // The surgeon's image first, over the arms and the plots.
  video_preview_barrier_ = new RelayoutBarrier(preview);
  centre_splitter()->insertWidget(0, video_preview_barrier_);
  centre_splitter()->setStretchFactor(0, 3);
}

void MainWindow::attach_console(ConsolePanels& panels) {
  if (console_panels_) return;
  console_panels_ = &panels;
  // The centre is what the operator looks at: the arms, large, over the plots.
  QSplitter* splitter = centre_splitter();
  auto* arms = new RelayoutBarrier(panels.arms());
  auto* plots = new RelayoutBarrier(panels.plots());
  splitter->addWidget(arms);
  splitter->addWidget(plots);
  splitter->setStretchFactor(splitter->indexOf(arms), 2);
  splitter->setStretchFactor(splitter->indexOf(plots), 3);

  QDockWidget* instrument = findChild<QDockWidget*>(QStringLiteral("instrumentDock"));
  QDockWidget* controls = dock_panel(scrollable(panels.controls()), tr("Controls"), QStringLiteral("controlsDock"),
                                     Qt::LeftDockWidgetArea);
  if (instrument) tabifyDockWidget(controls, instrument);
  if (panels.master_pad()) {
    dock_panel(panels.master_pad(), tr("Master pad"), QStringLiteral("masterPadDock"), Qt::LeftDockWidgetArea);
  }
  controls->raise();
  QDockWidget* link = dock_panel(scrollable(panels.link()), tr("Link"), QStringLiteral("linkDock"),
                                 Qt::RightDockWidgetArea);
  // The events under the link, beside the centre: the centre keeps the
  // screen's height for the picture, the arms and the plots (docs/gui.md).
  // Docks added to a side area stack top to bottom.
  dock_panel(new RelayoutBarrier(panels.events()), tr("Events"), QStringLiteral("eventsDock"),
             Qt::RightDockWidgetArea);
  QDockWidget* robot = dock_panel(scrollable(panels.robot()), tr("Robot"), QStringLiteral("robotDock"),
                                  Qt::RightDockWidgetArea);
  tabifyDockWidget(link, robot);
  link->raise();
  // A G1 session: its bridge's state is what the operator needs beside the arms.
  connect(panels.robot(), &RobotPanel::bridgeAppeared, robot, &QDockWidget::raise);
  default_state_ = saveState();  // View ▸ Reset layout returns to it
}

void MainWindow::show_notice(const QString& text, bool warning) {
  notice_->setText(text);
  notice_->setProperty("warning", warning);
  notice_->setStyleSheet(warning ? QStringLiteral("QLabel { background: #fff3cd; color: #5c3c00; "
                                                  "border: 2px solid #d9a400; font-weight: bold; }")
                                 : QStringLiteral("QLabel { background: #e7f1ff; color: #0b3d91; }"));
  notice_->setVisible(!text.isEmpty());
}

QString MainWindow::notice() const { return notice_->isVisible() ? notice_->text() : QString(); }

void MainWindow::closeEvent(QCloseEvent* event) {
  save_layout();
  QMainWindow::closeEvent(event);
}

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->setObjectName(QStringLiteral("fileMenu"));
  QAction* open_profile = file->addAction(tr("&Open instrument profile…"));
  open_profile->setObjectName(QStringLiteral("openProfileAction"));
  open_profile->setShortcut(QKeySequence::Open);
  connect(open_profile, &QAction::triggered, instrument_panel_,
          &InstrumentPanel::choose_profile_file);
  QAction* settings = file->addAction(tr("&Settings…"));
  settings->setObjectName(QStringLiteral("settingsAction"));
  settings->setShortcut(QKeySequence::Preferences);
  connect(settings, &QAction::triggered, this, &MainWindow::settingsRequested);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"));
  quit->setObjectName(QStringLiteral("quitAction"));
  quit->setShortcut(QKeySequence::Quit);
  connect(quit, &QAction::triggered, this, &QWidget::close);

  view_menu_ = menuBar()->addMenu(tr("&View"));
  view_menu_->setObjectName(QStringLiteral("viewMenu"));
  QAction* reset = view_menu_->addAction(tr("&Reset layout"));
  reset->setObjectName(QStringLiteral("resetLayoutAction"));
  connect(reset, &QAction::triggered, this, &MainWindow::reset_layout);
  view_menu_->addSeparator();

  QMenu* calibration = menuBar()->addMenu(tr("&Calibration"));
  calibration->setObjectName(QStringLiteral("calibrationMenu"));
  const struct {
    QString text;
    const char* name;
    void (MainWindow::*signal)();
  } wizards[] = {
      {tr("Camera &intrinsics (ChArUco)…"), "intrinsicsWizardAction", &MainWindow::intrinsicsCalibrationRequested},
      {tr("&RCM from the trainer board…"), "rcmWizardAction", &MainWindow::rcmCalibrationRequested},
      {tr("&Endoscope registration…"), "registrationWizardAction", &MainWindow::registrationRequested},
  };
  for (const auto& wizard : wizards) {
    QAction* action = calibration->addAction(wizard.text);
    action->setObjectName(QString::fromLatin1(wizard.name));
    connect(action, &QAction::triggered, this, wizard.signal);
  }

  // The study's menu and windows live in their own class (docs/study.md).
  menuBar()->addMenu((new study::StudyController(this))->menu());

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
