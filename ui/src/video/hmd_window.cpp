#include "lapsurgie/ui/video/hmd_window.hpp"

#include <QCloseEvent>
#include <QGuiApplication>
#include <QKeyEvent>
#include <QScreen>
#include <QVBoxLayout>
#include <QWindow>

#include "../display_format.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"

namespace lapsurgie::ui::video {

namespace {

/// Whether the HUD would show `a` and `b` alike (θ only as drawn, when
/// warned): the telemetry comes at 30 Hz, the HUD is painted again only when
/// what it shows changed.
bool same_on_screen(const HudState& a, const HudState& b) {
  for (std::size_t i = 0; i < a.arms.size(); ++i) {
    const HudArm& x = a.arms[i];
    const HudArm& y = b.arms[i];
    if (x.state != y.state || x.theta_level != y.theta_level) return false;
    if (x.theta_level == ThetaLevel::normal) continue;
    if (x.theta_index != y.theta_index ||
        ui::detail::fixed(QLocale(), x.theta_deg, 1) != ui::detail::fixed(QLocale(), y.theta_deg, 1)) {
      return false;
    }
  }
  return a.faults == b.faults && a.unsecured_link == b.unsecured_link;
}

}  // namespace

ScreenChoice choose_screen(const QString& name) {
  ScreenChoice choice;
  choice.screen = QGuiApplication::primaryScreen();
  const QString primary = choice.screen ? choice.screen->name() : QObject::tr("(none)");
  if (name.isEmpty()) {
    choice.note = QObject::tr("No HMD screen chosen in the settings: using the primary screen %1.").arg(primary);
    return choice;
  }
  for (QScreen* screen : QGuiApplication::screens()) {
    if (screen->name() == name) {
      choice.screen = screen;
      choice.note.clear();
      return choice;
    }
  }
  QStringList names;
  for (QScreen* screen : QGuiApplication::screens()) names << screen->name();
  choice.note = QObject::tr("The HMD screen \"%1\" is not connected (screens: %2): using the primary screen %3.")
                    .arg(name, names.join(QStringLiteral(", ")), primary);
  return choice;
}

HmdWindow::HmdWindow(VideoFeed& feed, ViewBackend backend, QWidget* parent)
    : QWidget(parent, Qt::Window | Qt::FramelessWindowHint), feed_(feed) {
  setWindowTitle(tr("LapSurgie HMD"));
  setAttribute(Qt::WA_DeleteOnClose, false);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  view_ = new StereoView(backend, this);
  layout->addWidget(view_);
  setStyleSheet(QStringLiteral("background: black;"));
  setCursor(Qt::BlankCursor);
  view_->setOverlay([this](QPainter& painter, const lapsurgie::video::SbsLayout& sbs) {
    for (const HudLayout& eye : hud_layouts_for(sbs)) paint_hud_layout(painter, eye);
  });
  connect(&feed_, &VideoFeed::frameArrived, view_, &StereoView::showFrame);
  connect(view_, &StereoView::presented, &feed_, &VideoFeed::presented);
  connect(&feed_, &VideoFeed::summaryChanged, view_, &StereoView::refresh);
  connect(&feed_, &VideoFeed::stateChanged, view_, &StereoView::refresh);
  if (feed_.latest()) view_->showFrame(*feed_.latest());
}

QString HmdWindow::showOn(const QString& screen_name) {
  const ScreenChoice choice = choose_screen(screen_name);
  if (choice.screen) {
    if (!windowHandle()) create();
    windowHandle()->setScreen(choice.screen);
    setGeometry(choice.screen->geometry());
  }
  showFullScreen();
  return choice.note;
}

void HmdWindow::setSbsMode(lapsurgie::video::SbsMode mode) { view_->setSbsMode(mode); }

lapsurgie::video::SbsMode HmdWindow::sbsMode() const { return view_->sbsMode(); }

void HmdWindow::setHudDisparity(int disparity_px) {
  disparity_px_ = disparity_px;
  view_->refresh();
}

void HmdWindow::setHudInformationVisible(bool visible) {
  information_visible_ = visible;
  view_->refresh();
}

HudVideo HmdWindow::hudVideo() const { return hud_video(feed_); }

std::optional<VideoWarning> HmdWindow::warning() const { return video_warning(hudVideo(), locale()); }

std::array<HudLayout, 2> HmdWindow::hudLayouts() const { return hud_layouts_for(view_->currentLayout()); }

std::array<HudLayout, 2> HmdWindow::hud_layouts_for(const lapsurgie::video::SbsLayout& sbs) const {
  // The view's font (the painter's on its surface), so that both give the same layout.
  return hud_layouts(sbs, view_->sbsMode(), disparity_px_, hud_, hudVideo(), view_->font(), information_visible_);
}

void HmdWindow::setHudState(const HudState& state) {
  const bool changed = !same_on_screen(hud_, state);
  hud_ = state;
  if (changed) view_->refresh();
}

void HmdWindow::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Escape) {
    close();
    return;
  }
  QWidget::keyPressEvent(event);
}

void HmdWindow::closeEvent(QCloseEvent* event) {
  QWidget::closeEvent(event);
  emit closed();
}

}  // namespace lapsurgie::ui::video
