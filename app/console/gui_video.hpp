#pragma once
// The window console's video: the plan's source opened for the display path
// this machine has (OpenGL: I420 planes to the GPU; otherwise BGRx converted
// in the source's streaming thread), the preview in the main window, the HUD
// following the session, the HMD window, and the report's "video" block.

#include <QObject>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/devices/video/stereo_source.hpp"
#include "lapsurgie/teleop/config.hpp"
#include "lapsurgie/ui/preferences.hpp"
#include "video_setup.hpp"

namespace lapsurgie::ui {
class ConsolePanels;
class MainWindow;
namespace video {
class VideoFeed;
class VideoPanels;
}
}  // namespace lapsurgie::ui

namespace lapsurgie::app {

class GuiVideo {
 public:
  /// Builds the video panels into `window`; a source that cannot be built is
  /// said on the window's notice line and on stderr (the console runs on).
  GuiVideo(const VideoPlan& plan, const ui::Preferences& preferences, ui::MainWindow& window);
  ~GuiVideo();
  GuiVideo(const GuiVideo&) = delete;
  GuiVideo& operator=(const GuiVideo&) = delete;

  /// The HUD follows this session (θ against each arm's θmax).
  void follow_session(ui::ConsolePanels& panels, const teleop::TeleopConfig& config);
  /// The HUD's UNSECURED LINK (plain DDS: security_setup.hpp).
  void set_unsecured_link(bool unsecured);
  void apply_preferences(const ui::Preferences& preferences);
  void open_hmd();
  /// The endoscope's feed (the calibration wizards watch it); null without video.
  [[nodiscard]] ui::video::VideoFeed* endoscope_feed() const;
  /// Refreshes the figures first.
  [[nodiscard]] nlohmann::json report();

 private:
  VideoPlan plan_;
  ui::video::VideoPanels* panels_ = nullptr;  ///< owned by the window
  /// Which display path draws the frames: "opengl" (I420 textures, shader) or "raster" (BGRx).
  std::string view_ = "none";
  std::vector<devices::video::SourceEvent> events_;
  QMetaObject::Connection events_connection_;  ///< captures this: cut when this goes
  std::int64_t start_steady_ns_ = 0;
};

}  // namespace lapsurgie::app
