// Where the main window goes and how its space is shared (docs/gui.md).
#include <QDockWidget>
#include <QGuiApplication>
#include <QLayout>
#include <QScreen>
#include <QSettings>
#include <QSplitter>
#include <QTimer>
#include <algorithm>

#include "lapsurgie/ui/main_window.hpp"

namespace lapsurgie::ui {
namespace {

// The endoscope's eyes are 16:9; the preview shows both side by side.
constexpr double kPreviewAspect = 32.0 / 9.0;
constexpr double kPlotsShare = 0.36;       // of the centre's height: "at least a third"
constexpr double kLeftDockMaxShare = 0.2;  // of the window's width
constexpr double kRightDockShare = 0.25;
constexpr int kSettleMs = 1500;  // a window manager maximises after the first show
// Below this width (a 1366×768 laptop) there is no room for a left column:
// the controls go into the right one, as its first tab.
constexpr int kNarrowScreenWidth = 1600;

bool fits_a_screen(const QRect& frame) {
  for (const QScreen* screen : QGuiApplication::screens()) {
    if (screen->availableGeometry().contains(frame)) return true;
  }
  return false;
}

int dock_width(const QDockWidget* dock) {
  return dock ? dock->minimumSizeHint().width() : 0;
}

}  // namespace

bool MainWindow::restore_layout() {
  QSettings settings;
  const QRect frame = settings.value(QStringLiteral("window/frame")).toRect();
  const bool maximized = settings.value(QStringLiteral("window/maximized")).toBool();
  const QByteArray geometry = settings.value(QStringLiteral("window/geometry")).toByteArray();
  if (geometry.isEmpty() || (!maximized && !fits_a_screen(frame))) return false;
  restoreGeometry(geometry);
  restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  return true;
}

void MainWindow::save_layout() const {
  QSettings settings;
  settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
  settings.setValue(QStringLiteral("window/frame"), frameGeometry());
  settings.setValue(QStringLiteral("window/maximized"), isMaximized());
}

void MainWindow::present() {
  if (restore_layout()) {
    show();
    return;
  }
  if (const QScreen* target = screen()) setGeometry(target->availableGeometry());
  arrange_for_screen();
  showMaximized();
  apply_default_sizes();
  // The window manager may maximise a moment later: size the parts again then.
  QTimer::singleShot(kSettleMs / 3, this, &MainWindow::apply_default_sizes);
  QTimer::singleShot(kSettleMs, this, &MainWindow::apply_default_sizes);
}

void MainWindow::reset_layout() {
  if (!default_state_.isEmpty()) restoreState(default_state_);
  arrange_for_screen();
  if (!isMaximized()) {
    if (const QScreen* target = screen()) setGeometry(target->availableGeometry());
    showMaximized();
  }
  apply_default_sizes();
}

void MainWindow::arrange_for_screen() {
  const QScreen* target = screen();
  auto* controls = findChild<QDockWidget*>(QStringLiteral("controlsDock"));
  auto* link = findChild<QDockWidget*>(QStringLiteral("linkDock"));
  if (!target || !controls || !link || target->availableGeometry().width() >= kNarrowScreenWidth) return;
  tabifyDockWidget(link, controls);
  if (auto* instrument = findChild<QDockWidget*>(QStringLiteral("instrumentDock"))) tabifyDockWidget(link, instrument);
  controls->raise();
}

void MainWindow::apply_default_sizes() {
  const int width = this->width();
  auto* controls = findChild<QDockWidget*>(QStringLiteral("controlsDock"));
  auto* link = findChild<QDockWidget*>(QStringLiteral("linkDock"));
  auto* events = findChild<QDockWidget*>(QStringLiteral("eventsDock"));
  QList<QDockWidget*> docks;
  QList<int> widths;
  if (controls && dockWidgetArea(controls) == Qt::LeftDockWidgetArea) {
    docks << controls;
    widths << std::min(dock_width(controls), static_cast<int>(kLeftDockMaxShare * width));
  }
  if (link) {
    docks << link;
    widths << std::max(dock_width(link), static_cast<int>(kRightDockShare * width));
  }
  if (!docks.isEmpty()) resizeDocks(docks, widths, Qt::Horizontal);
  if (link && events) resizeDocks({link, events}, {height() / 2, height() / 2}, Qt::Vertical);
  if (layout()) layout()->activate();
  if (centralWidget()->layout()) centralWidget()->layout()->activate();
  if (!centre_splitter_ || centre_splitter_->count() == 0) return;

  // Centre: picture, arms, plots (those present, in that order).
  const int total = centre_splitter_->height() - (centre_splitter_->count() - 1) * centre_splitter_->handleWidth();
  QList<int> sizes;
  int used = 0;
  int plots_index = -1;
  for (int i = 0; i < centre_splitter_->count(); ++i) {
    QWidget* part = centre_splitter_->widget(i);
    const int minimum = part->minimumSizeHint().height();
    int size = minimum;
    if (part == video_preview_barrier_) {
      // Room beside the picture: the preview's own minimum (its figure lines
      // and button) and a few lines more; a short screen cuts it back below.
      const int around_picture = minimum + 5 * fontMetrics().lineSpacing();
      size = std::max(minimum, static_cast<int>(centre_splitter_->width() / kPreviewAspect) + around_picture);
    } else if (i == centre_splitter_->count() - 1 && console_panels_) {
      plots_index = i;
      size = std::max(minimum, static_cast<int>(kPlotsShare * total));
    }
    sizes << size;
    used += size;
  }
  // The picture gives way first when the screen is short; the plots take what is left.
  if (used > total && !sizes.isEmpty() && centre_splitter_->widget(0) == video_preview_barrier_) {
    const int minimum = video_preview_barrier_->minimumSizeHint().height();
    const int cut = std::min(used - total, sizes[0] - minimum);
    sizes[0] -= cut;
    used -= cut;
  }
  if (used < total && plots_index >= 0) sizes[plots_index] += total - used;
  centre_splitter_->setSizes(sizes);
}

}  // namespace lapsurgie::ui
