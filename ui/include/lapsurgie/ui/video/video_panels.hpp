#pragma once
// The console's video, wired: one VideoFeed from the application's source,
// the preview for the main window's centre, and the head-mounted display's
// window (opened from the preview's button or at start) on the screen, in
// the side-by-side mode and with the HUD disparity of the preferences. The
// HUD follows the session's telemetry and faults when there is a session.

#include <QObject>
#include <QPointer>
#include <array>
#include <memory>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/video/stereo_source.hpp"
#include "lapsurgie/ui/events_panel.hpp"
#include "lapsurgie/ui/preferences.hpp"
#include "lapsurgie/ui/video/hmd_window.hpp"
#include "lapsurgie/ui/video/hud.hpp"
#include "lapsurgie/ui/video/stereo_view.hpp"

class QWidget;

namespace lapsurgie::ui {

class ConsolePanels;
struct TelemetryBatch;

namespace video {

class VideoFeed;
class VideoPreview;

class VideoPanels : public QObject {
  Q_OBJECT

 public:
  /// The preview is created as a child of `window` (the main window places it).
  VideoPanels(ViewBackend backend, const Preferences& preferences, QWidget* window);
  ~VideoPanels() override;

  /// Starts the feed on `source`; the error is the source's.
  Expected<bool> start(std::unique_ptr<devices::video::StereoSource> source, const QString& label);
  /// The HUD shows the session's arms (state, θ against each arm's θmax and
  /// the warning band) and its active faults; each new frame presented is
  /// the session's video heartbeat (ConsoleControl::frame_presented).
  void follow_session(ConsolePanels& panels, const std::array<double, 2>& theta_max_rad);
  void apply_preferences(const Preferences& preferences);
  /// The HUD says UNSECURED LINK while the robot link is plain DDS.
  void set_unsecured_link(bool unsecured);

  /// Opens (on the preferred screen, full screen) or closes the HMD window.
  void set_hmd_open(bool open);

  [[nodiscard]] VideoFeed& feed() const { return *feed_; }
  [[nodiscard]] VideoPreview* preview() const { return preview_; }
  [[nodiscard]] HmdWindow* hmd() const { return hmd_; }  ///< null while closed

 signals:
  /// Something the operator should read (the HMD's screen was not found …).
  void notice(const QString& text);

 private:
  void show_telemetry(const TelemetryBatch& batch);

  ViewBackend backend_;
  bool unsecured_link_ = false;
  Preferences preferences_;
  VideoFeed* feed_;
  VideoPreview* preview_;
  QPointer<HmdWindow> hmd_;
  HudState hud_;
  ActiveFaults faults_;
  std::array<double, 2> theta_max_rad_{};
};

}  // namespace video
}  // namespace lapsurgie::ui
