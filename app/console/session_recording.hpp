#pragma once
// The console's memory of a session (docs/recording.md): the always-on
// journal, and the recording (a rosbag2 directory with the video beside it)
// started by --record, the Record button or a study trial. Plain C++ (no
// Qt): the headless and the window console share it.
//
// Threads: the journal_* calls and start/stop_recording come from the
// owner's thread (main or GUI); on_master_sample from the session's posting
// threads (never blocks); on_video_frame from the video source's thread.

#include <cstdint>
#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/recording/session_recorder.hpp"
#include "lapsurgie/devices/teleop_session.hpp"
#include "lapsurgie/devices/video/stereo_frame.hpp"
#include "lapsurgie/recording/session_journal.hpp"

namespace lapsurgie::app {

/// The configuration a session runs with, for the journal's config_in_use.
struct ConfigInUse {
  std::string source;  ///< the file, or "shipped"
  std::filesystem::path base_dir;
  std::string text;    ///< the JSON as loaded
};

/// The configuration file (or the shipped one when none) as the journal keeps it.
ConfigInUse config_in_use(const std::optional<std::string>& file);

/// Where the recording's video goes: the running source's recording branch.
struct VideoRecordingHooks {
  std::function<Expected<void>(const std::string& file)> start;
  std::function<void()> stop;
  /// The file being written now (a restarted source continues into
  /// video_0_1.mkv …); callable from the source's frame callback.
  std::function<std::string()> current_file;
};

class SessionRecording {
 public:
  /// Opens the journal (`journal_file`, or SessionJournal::default_file()).
  static Expected<std::unique_ptr<SessionRecording>> open(const std::optional<std::string>& journal_file);
  ~SessionRecording();
  SessionRecording(const SessionRecording&) = delete;
  SessionRecording& operator=(const SessionRecording&) = delete;

  [[nodiscard]] recording::SessionJournal& journal() { return *journal_; }

  // ---- the journal's lines (owner's thread) ------------------------------------
  void journal_session_start(const std::vector<std::string>& arguments, const std::string& master, bool demo);
  void journal_config(const ConfigInUse& config, const teleop::TeleopConfig& in_use);
  /// The calibration the session starts with (before its first cycle).
  void journal_session_calibration(const devices::SessionOptions& options);
  void journal_rcm_calibration(teleop::Arm arm, const teleop::RcmCalibration& calibration, bool before_start);
  void journal_base_T_cam(const Eigen::Isometry3d& base_T_cam, bool before_start);
  void journal_event(const teleop::Event& event);
  void journal_operator(const std::string& name, std::optional<teleop::Arm> arm, const std::string& message,
                        nlohmann::json detail = nlohmann::json::object());
  void journal_line(recording::JournalKind kind, const std::string& name, const std::string& message,
                    nlohmann::json detail = nlohmann::json::object());
  void journal_session_end(const std::string& message);

  // ---- the session ----------------------------------------------------------------
  /// Before session.start(): hears its master samples; the loop clock's
  /// offset to the system clock is taken now.
  void attach(devices::TeleopSession& session, bool master_on_dds);
  /// Owner's thread, ≥ 1 Hz: a recording that stopped by itself (disk
  /// full, a write error) is closed and journalled.
  void poll();
  void set_video_hooks(VideoRecordingHooks hooks);
  /// The video source's thread: one decoded frame (kept while recording).
  void on_video_frame(const devices::video::StereoFrame& frame);

  // ---- recording --------------------------------------------------------------------
  /// Starts a recording into `directory` (created; refused if not empty).
  Expected<std::filesystem::path> start_recording(const std::filesystem::path& directory);
  /// A new directory under `parent`: recording-YYYYMMDD-HHMMSS.
  Expected<std::filesystem::path> start_recording_in(const std::filesystem::path& parent);
  /// Stops the recording (metadata final); `reason` goes to the journal.
  void stop_recording(const std::string& reason = "");
  [[nodiscard]] bool recording() const;
  [[nodiscard]] std::optional<devices::recording::RecorderStatus> recorder_status() const;
  /// s since the recording started (0 when not recording).
  [[nodiscard]] double recording_seconds() const;
  /// Why the last recording stopped by itself (disk full …); empty otherwise.
  [[nodiscard]] std::string stopped_reason() const;

 private:
  explicit SessionRecording(std::unique_ptr<recording::SessionJournal> journal);
  [[nodiscard]] double loop_now() const;
  void start_video(const std::filesystem::path& directory);

  std::unique_ptr<recording::SessionJournal> journal_;
  devices::TeleopSession* session_ = nullptr;
  std::int64_t loop_zero_wall_ns_ = 0;  ///< system clock at loop t = 0
  VideoRecordingHooks video_;
  mutable std::mutex recorder_mutex_;   ///< guards recorder_ (feeds take it briefly)
  std::shared_ptr<devices::recording::SessionRecorder> recorder_;
  std::string video_file_;              ///< relative to the recording, while video records
  std::filesystem::path recording_directory_;  ///< of the running recording
  std::int64_t recording_started_ns_ = 0;
  std::string stopped_reason_;
  bool master_on_dds_ = false;
  /// The newest config and calibration lines: repeated at each recording's
  /// start, so that a bag says what its cycles ran with (replay reads them).
  std::optional<recording::JournalEntry> config_entry_;
  std::array<std::optional<recording::JournalEntry>, 2> rcm_entries_;
  std::optional<recording::JournalEntry> base_T_cam_entry_;
  std::optional<recording::JournalEntry> session_entry_;
};

/// For people: the recorder's state in one line ("recording to DIR: 12034 messages, 0 dropped").
std::string describe_recording(const devices::recording::RecorderStatus& status);

}  // namespace lapsurgie::app
