#pragma once
// The window console's recording (docs/recording.md): the Record button and
// File ▸ Open recording… wired to the session's recording, the video
// source's H.264 branch and frame times, and --review DIR (a recording
// opened without a robot).

#include <QObject>
#include <QPointer>
#include <QTimer>
#include <filesystem>
#include <optional>
#include <string>

#include "lapsurgie/ui/review/recording_actions.hpp"
#include "session_recording.hpp"

namespace lapsurgie::ui {
class MainWindow;
}

namespace lapsurgie::app {

class GuiVideo;

class GuiRecording final : public ui::review::RecordingActions {
 public:
  /// `with_session`: the Record button works (without a session it says why).
  GuiRecording(ui::MainWindow& window, SessionRecording& recording, GuiVideo& video, bool with_session);
  ~GuiRecording() override;
  GuiRecording(const GuiRecording&) = delete;
  GuiRecording& operator=(const GuiRecording&) = delete;

  Expected<std::string> start_recording() override;
  void stop_recording() override;
  [[nodiscard]] ui::review::RecordingIndicator status() const override;

  /// Where the Record button's recordings go: $XDG_DATA_HOME/lapsurgie-console/recordings.
  [[nodiscard]] static std::filesystem::path recordings_directory();

 private:
  SessionRecording& recording_;
  bool with_session_;
  std::string last_directory_;
  QTimer poll_;  ///< the recording's own stop (disk full) noticed at 2 Hz
};

/// --review DIR: the review window alone (closed after `quit_after_s` when
/// given, for smoke runs); says on stdout what it opened; returns the exit code.
/// With `screenshot_dir`, DIR/review.png is written then (at the recording's middle).
int run_review(const std::string& directory, std::optional<double> quit_after_s = std::nullopt,
               const std::optional<std::string>& screenshot_dir = std::nullopt);
/// Opens the review window for `directory` (File ▸ Open recording…); a
/// recording that does not read is said in a message box.
void open_review_window(const std::string& directory, QWidget* parent);

}  // namespace lapsurgie::app
