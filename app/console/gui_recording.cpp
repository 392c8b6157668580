#include "gui_recording.hpp"

#include <QApplication>
#include <QMessageBox>
#include <QStandardPaths>
#include <chrono>
#include <iostream>

#include "gui_video.hpp"
#include "lapsurgie/devices/recording/recording_reader.hpp"
#include "lapsurgie/devices/video/recorded_video.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/ui/main_window.hpp"
#include "lapsurgie/ui/review/recording_controller.hpp"
#include "lapsurgie/ui/review/review_window.hpp"
#include "lapsurgie/ui/video/video_feed.hpp"

namespace lapsurgie::app {
namespace {

ui::review::VideoOpener video_opener() {
  return [](const std::filesystem::path& file) { return devices::video::RecordedVideo::open(file); };
}

/// θmax of each arm from the recording's configuration (the shipped one's when it has none).
ui::review::ReviewOptions review_options(const devices::recording::Recording& recording) {
  ui::review::ReviewOptions options;
  teleop::TeleopConfig config = teleop::default_config();
  for (const auto& entry : recording.journal) {
    if (entry.name != "config_in_use" || !entry.detail.contains("text")) continue;
    const std::string text = entry.detail.value("text", std::string());
    const std::filesystem::path base = entry.detail.value("base_dir", std::string("."));
    if (auto parsed = teleop::parse_config(text, entry.detail.value("source", std::string("config")), base)) {
      config = parsed.value();
    }
    break;
  }
  for (teleop::Arm arm : teleop::kArms) {
    options.theta_max_rad[teleop::index_of(arm)] = config.arm(arm).profile.theta_max;
  }
  return options;
}

/// A review window of its own (deleted on close), or why not.
Expected<ui::review::ReviewWindow*> make_review_window(const std::string& directory) {
  auto recording = devices::recording::read_recording(directory);
  if (!recording) return recording.error();
  ui::review::ReviewOptions options = review_options(recording.value());
  auto* window = new ui::review::ReviewWindow(std::move(recording).value(), video_opener(), options);
  window->setAttribute(Qt::WA_DeleteOnClose);
  window->setWindowTitle(QObject::tr("Review: %1").arg(QString::fromStdString(directory)));
  window->resize(1440, 900);
  return window;
}

}  // namespace

GuiRecording::GuiRecording(ui::MainWindow& window, SessionRecording& recording, GuiVideo& video, bool with_session)
    : recording_(recording), with_session_(with_session) {
  if (ui::video::VideoFeed* feed = video.endoscope_feed()) {
    feed->setFrameObserver([&recording](const devices::video::StereoFrame& frame) { recording.on_video_frame(frame); });
    recording.set_video_hooks({[feed](const std::string& file) { return feed->startRecording(file); },
                               [feed] { feed->stopRecording(); },
                               [feed] { return feed->recordingFile(); }});
  }
  // Owned by the window (a QObject child): it goes with it.
  new ui::review::RecordingController(window, this, [&window](const QString& directory) {
    open_review_window(directory.toStdString(), &window);
  });
  QObject::connect(&poll_, &QTimer::timeout, &window, [this] { recording_.poll(); });
  poll_.start(500);
}

GuiRecording::~GuiRecording() {
  poll_.stop();
  recording_.set_video_hooks({});
}

std::filesystem::path GuiRecording::recordings_directory() {
  const QString data = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation);
  return std::filesystem::path(data.toStdString()) / "recordings";
}

Expected<std::string> GuiRecording::start_recording() {
  if (!with_session_) return Error{"no session is running: there is nothing to record"};
  auto started = recording_.start_recording_in(recordings_directory());
  if (!started) return started.error();
  last_directory_ = started.value().string();
  return last_directory_;
}

void GuiRecording::stop_recording() { recording_.stop_recording("stopped by the operator"); }

ui::review::RecordingIndicator GuiRecording::status() const {
  ui::review::RecordingIndicator indicator;
  if (const auto status = recording_.recorder_status()) {
    indicator.recording = true;
    indicator.directory = status->directory.string();
    indicator.messages = status->messages;
  } else {
    indicator.directory = last_directory_;
  }
  indicator.seconds = recording_.recording_seconds();
  indicator.stopped_reason = recording_.stopped_reason();
  return indicator;
}

void open_review_window(const std::string& directory, QWidget* parent) {
  auto window = make_review_window(directory);
  if (!window) {
    QMessageBox::warning(parent, QObject::tr("Recording not opened"), QString::fromStdString(window.error().message));
    return;
  }
  window.value()->show();
}

int run_review(const std::string& directory, std::optional<double> quit_after_s,
               const std::optional<std::string>& screenshot_dir) {
  auto window = make_review_window(directory);
  if (!window) {
    std::cerr << "lapsurgie-console: --review: " << window.error().message << "\n";
    return 1;
  }
  ui::review::ReviewWindow* review = window.value();
  const devices::recording::Recording& recording = review->recording();
  std::cout << "lapsurgie-console: review of " << directory << ": " << review->duration() << " s, "
            << recording.cycles.size() << " cycles, " << recording.journal.size() << " journal lines, "
            << recording.video_frames.size() << " video frames" << std::endl;
  review->show();
  if (quit_after_s) {
    QTimer::singleShot(std::chrono::milliseconds(static_cast<long long>(*quit_after_s * 1000.0)), review,
                       [review, screenshot_dir] {
      // The middle of the recording, as a smoke run checks it: a cycle and a frame there.
      review->setCurrentTime(0.5 * review->duration());
      if (screenshot_dir) review->grab().save(QString::fromStdString(*screenshot_dir + "/review.png"));
      std::cout << "lapsurgie-console: review shown at " << review->currentTime() << " s: frame "
                << (review->shownFrame() ? std::to_string(*review->shownFrame()) : std::string("none")) << ", cycle "
                << (review->currentCycle() ? std::to_string(*review->currentCycle()) : std::string("none"))
                << std::endl;
      review->close();
    });
  }
  return QApplication::exec();
}

}  // namespace lapsurgie::app
