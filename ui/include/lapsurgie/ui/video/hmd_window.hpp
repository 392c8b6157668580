#pragma once
// The head-mounted display's window: frameless and full screen on the screen
// chosen in the settings, showing both eyes side by side (full or half SBS,
// as the display takes it) and the HUD in both eyes at one depth. It shows
// its feed's frames and reports what it put on screen back to the feed.

#include <QString>
#include <QWidget>
#include <array>

#include "lapsurgie/ui/video/hud.hpp"
#include "lapsurgie/ui/video/stereo_view.hpp"
#include "lapsurgie/video/sbs_layout.hpp"

class QScreen;

namespace lapsurgie::ui::video {

class VideoFeed;

struct ScreenChoice {
  QScreen* screen = nullptr;  ///< never null while the application has a screen
  QString note;               ///< why it is not the requested one ("" when it is)
};
/// The screen named `name` (QScreen::name(), e.g. "HDMI-1"); the primary
/// screen when the name is empty or no screen has it, saying so in `note`.
ScreenChoice choose_screen(const QString& name);

class HmdWindow : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kDefaultHudDisparityPx = 8;

  /// A top-level window (no parent): frameless; call showOn() to put it on
  /// its screen. The feed must outlive the window.
  HmdWindow(VideoFeed& feed, ViewBackend backend, QWidget* parent = nullptr);

  /// Moves to the chosen screen and shows full screen there. Returns the
  /// choice's note ("" when the named screen was found).
  QString showOn(const QString& screen_name);

  void setSbsMode(lapsurgie::video::SbsMode mode);
  [[nodiscard]] lapsurgie::video::SbsMode sbsMode() const;
  /// The HUD's disparity (output pixels, hud_disparity()); 0 puts it at the screen's depth.
  void setHudDisparity(int disparity_px);
  [[nodiscard]] int hudDisparity() const { return disparity_px_; }
  /// false hides the information (arms, faults, latency); the FROZEN / NO
  /// VIDEO warning is always drawn.
  void setHudInformationVisible(bool visible);

  [[nodiscard]] StereoView* view() const { return view_; }
  [[nodiscard]] const HudState& hudState() const { return hud_; }
  [[nodiscard]] HudVideo hudVideo() const;
  /// The warning the HUD shows now (nullopt: the image is live).
  [[nodiscard]] std::optional<VideoWarning> warning() const;
  /// Where the HUD's texts go in each eye now, exactly as painted (for the
  /// tests: what is drawn, without guessing from pixels).
  [[nodiscard]] std::array<HudLayout, 2> hudLayouts() const;

 public slots:
  void setHudState(const lapsurgie::ui::video::HudState& state);

 signals:
  /// The window was closed (Escape, or the window manager).
  void closed();

 protected:
  void keyPressEvent(QKeyEvent* event) override;
  void closeEvent(QCloseEvent* event) override;

 private:
  [[nodiscard]] std::array<HudLayout, 2> hud_layouts_for(const lapsurgie::video::SbsLayout& sbs) const;

  VideoFeed& feed_;
  StereoView* view_;
  HudState hud_;
  int disparity_px_ = kDefaultHudDisparityPx;
  bool information_visible_ = true;
};

}  // namespace lapsurgie::ui::video
