#include "session_recording.hpp"

#include <chrono>
#include <ctime>
#include <iomanip>
#include <sstream>

#include "lapsurgie/build_info.hpp"
#include "lapsurgie/io/text_file.hpp"
#include "lapsurgie/teleop/shipped_config.hpp"
#include "lapsurgie/teleop/telemetry.hpp"

namespace lapsurgie::app {
namespace {

using recording::JournalEntry;
using recording::JournalKind;

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string local_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  std::ostringstream text;
  text << std::put_time(&local, "%Y%m%d-%H%M%S");
  return text.str();
}

nlohmann::json pose_json(const Eigen::Isometry3d& a_T_b) {
  std::array<double, 3> position{};
  std::array<double, 4> quaternion{};
  teleop::store_pose(a_T_b, position, quaternion);
  return {{"position", position}, {"quaternion_xyzw", quaternion}};
}

/// The entry again, marked as in effect before the recording's first cycle.
JournalEntry repeated(JournalEntry entry) {
  entry.wall_ns = 0;
  if (entry.detail.contains("before_start")) entry.detail["before_start"] = true;
  entry.detail["repeated_at_recording_start"] = true;
  return entry;
}

}  // namespace

ConfigInUse config_in_use(const std::optional<std::string>& file) {
  ConfigInUse config;
  if (!file) {
    config.source = "shipped";
    config.base_dir = std::filesystem::current_path();
    config.text = std::string(teleop::shipped_config_json());
    return config;
  }
  config.source = *file;
  config.base_dir = std::filesystem::absolute(*file).parent_path();
  auto text = io::read_text_file(*file);
  config.text = text ? text.value() : std::string();
  return config;
}

Expected<std::unique_ptr<SessionRecording>> SessionRecording::open(const std::optional<std::string>& journal_file) {
  if (journal_file) {
    auto journal = recording::SessionJournal::open(*journal_file);
    if (!journal) return journal.error();
    return std::unique_ptr<SessionRecording>(new SessionRecording(std::move(journal).value()));
  }
  auto journal = recording::SessionJournal::open(recording::SessionJournal::default_file());
  if (!journal) {
    // A home that cannot be written (a locked-down cart account) must not
    // leave the session without its journal: the temporary directory then.
    const std::filesystem::path fallback = std::filesystem::temp_directory_path() / "lapsurgie-journal" /
                                           recording::SessionJournal::default_file().filename();
    auto second = recording::SessionJournal::open(fallback);
    if (!second) return Error{journal.error().message + "; and " + second.error().message};
    journal = std::move(second);
  }
  return std::unique_ptr<SessionRecording>(new SessionRecording(std::move(journal).value()));
}

SessionRecording::SessionRecording(std::unique_ptr<recording::SessionJournal> journal) : journal_(std::move(journal)) {
  loop_zero_wall_ns_ = wall_now_ns();
  journal_->add_listener([this](const JournalEntry& entry) {
    const std::lock_guard lock(recorder_mutex_);
    if (recorder_) recorder_->on_journal(entry);
  });
}

SessionRecording::~SessionRecording() { stop_recording("the console is closing"); }

double SessionRecording::loop_now() const { return session_ != nullptr ? session_->loop_now() : -1.0; }

void SessionRecording::journal_line(JournalKind kind, const std::string& name, const std::string& message,
                                    nlohmann::json detail) {
  JournalEntry entry;
  entry.kind = kind;
  entry.loop_t = loop_now();
  entry.name = name;
  entry.message = message;
  entry.detail = std::move(detail);
  journal_->append(std::move(entry));
}

void SessionRecording::journal_session_start(const std::vector<std::string>& arguments, const std::string& master,
                                             bool demo) {
  JournalEntry entry;
  entry.kind = JournalKind::session;
  entry.name = "session_start";
  entry.message = "lapsurgie-console " + core_build_info().project_version + " started with master " + master;
  entry.detail = {{"program", "lapsurgie-console"},
                  {"arguments", arguments},
                  {"version", core_build_info().project_version},
                  {"master", master},
                  {"demo", demo},
                  {"loop_zero_wall_ns", loop_zero_wall_ns_}};
  session_entry_ = entry;
  journal_->append(std::move(entry));
}

void SessionRecording::journal_config(const ConfigInUse& config, const teleop::TeleopConfig& in_use) {
  JournalEntry entry;
  entry.kind = JournalKind::config;
  entry.name = "config_in_use";
  entry.message = "configuration " + config.source;
  nlohmann::json hold = nullptr;
  if (in_use.video.enabled && in_use.video.hold_when_lost) hold = in_use.video.hold_after;
  entry.detail = {{"source", config.source},
                  {"base_dir", config.base_dir.string()},
                  {"text", config.text},
                  {"loop_rate_hz", in_use.loop_rate},
                  {"video_hold_after_s", hold}};
  config_entry_ = entry;
  journal_->append(std::move(entry));
}

void SessionRecording::journal_rcm_calibration(teleop::Arm arm, const teleop::RcmCalibration& calibration,
                                               bool before_start) {
  JournalEntry entry;
  entry.kind = JournalKind::calibration;
  entry.loop_t = before_start ? -1.0 : loop_now();
  entry.arm = std::string(teleop::to_string(arm));
  entry.name = "rcm_calibration";
  entry.message = calibration.valid ? "RCM calibration in use" : calibration.reason;
  entry.detail = {{"valid", calibration.valid},
                  {"base_p_rcm", {calibration.base_p_rcm.x(), calibration.base_p_rcm.y(), calibration.base_p_rcm.z()}},
                  {"reason", calibration.reason},
                  {"expired", calibration.expired},
                  {"before_start", before_start}};
  rcm_entries_[teleop::index_of(arm)] = entry;
  journal_->append(std::move(entry));
}

void SessionRecording::journal_base_T_cam(const Eigen::Isometry3d& base_T_cam, bool before_start) {
  JournalEntry entry;
  entry.kind = JournalKind::calibration;
  entry.loop_t = before_start ? -1.0 : loop_now();
  entry.name = "base_T_cam";
  entry.message = "endoscope registration in use";
  entry.detail = pose_json(base_T_cam);
  entry.detail["before_start"] = before_start;
  base_T_cam_entry_ = entry;
  journal_->append(std::move(entry));
}

void SessionRecording::journal_session_calibration(const devices::SessionOptions& options) {
  for (teleop::Arm arm : teleop::kArms) {
    journal_rcm_calibration(arm, options.rcm_calibration[teleop::index_of(arm)], true);
  }
  if (options.registered_base_T_cam) journal_base_T_cam(*options.registered_base_T_cam, true);
}

void SessionRecording::journal_event(const teleop::Event& event) {
  JournalEntry entry;
  entry.kind = event.latches ? JournalKind::fault : JournalKind::event;
  entry.loop_t = event.t;
  if (event.arm) entry.arm = std::string(teleop::to_string(*event.arm));
  entry.name = event.name.c_str();
  entry.message = event.message.c_str();
  journal_->append(std::move(entry));
}

void SessionRecording::journal_operator(const std::string& name, std::optional<teleop::Arm> arm,
                                        const std::string& message, nlohmann::json detail) {
  JournalEntry entry;
  entry.kind = JournalKind::operator_action;
  entry.loop_t = loop_now();
  if (arm) entry.arm = std::string(teleop::to_string(*arm));
  entry.name = name;
  entry.message = message;
  entry.detail = std::move(detail);
  journal_->append(std::move(entry));
}

void SessionRecording::journal_session_end(const std::string& message) {
  journal_line(JournalKind::session, "session_end", message);
  journal_->sync();
}

void SessionRecording::attach(devices::TeleopSession& session, bool master_on_dds) {
  session_ = &session;
  master_on_dds_ = master_on_dds;
  // The loop clock's zero on the system clock, for the telemetry's stamps.
  const std::int64_t wall = wall_now_ns();
  loop_zero_wall_ns_ = wall - static_cast<std::int64_t>(session.loop_now() * 1e9);
  session.set_master_sample_observer([this](teleop::Arm arm, std::uint64_t index, const teleop::MasterSample& sample) {
    const std::lock_guard lock(recorder_mutex_);
    if (recorder_) recorder_->on_master_input(arm, index, sample);
  });
}

void SessionRecording::set_video_hooks(VideoRecordingHooks hooks) {
  video_ = std::move(hooks);
  // A recording started before the video existed (--record in the window) gets its video now.
  std::string directory;
  {
    const std::lock_guard lock(recorder_mutex_);
    if (!recorder_ || !video_file_.empty() || !video_.start) return;
    directory = recorder_->status().directory.string();
  }
  start_video(directory);
}

void SessionRecording::start_video(const std::filesystem::path& directory) {
  const std::string file = "video_0.mkv";
  if (auto video = video_.start((directory / file).string()); video) {
    const std::lock_guard lock(recorder_mutex_);
    video_file_ = file;
  } else {
    journal_line(JournalKind::recording, "video_not_recorded", video.error().message);
  }
}

void SessionRecording::on_video_frame(const devices::video::StereoFrame& frame) {
  const std::lock_guard lock(recorder_mutex_);
  if (!recorder_ || video_file_.empty() || frame.pts_ns < 0) return;
  // The frame's steady-clock times on the system clock (the bag's).
  const std::int64_t steady_to_wall = wall_now_ns() - steady_now_ns();
  devices::recording::RecordedVideoFrame recorded;
  recorded.wall_ns = (frame.delivered_steady_ns != 0 ? frame.delivered_steady_ns : steady_now_ns()) + steady_to_wall;
  recorded.file = video_file_;
  if (video_.current_file) {  // a restarted source writes the next numbered file
    const std::filesystem::path now = video_.current_file();
    if (!now.empty()) recorded.file = now.lexically_relative(recording_directory_).string();
  }
  recorded.source_sequence = frame.sequence;
  recorded.pts_ns = frame.pts_ns;
  recorded.first_packet_wall_ns = frame.first_packet_steady_ns != 0 ? frame.first_packet_steady_ns + steady_to_wall : 0;
  if (frame.stamp) {
    recorded.stamp_valid = true;
    recorded.stamp_capture_ns = frame.stamp->capture_ns;
    recorded.stamp_frame_index = frame.stamp->frame_index;
  }
  recorded.eye_width = frame.eye_width();
  recorded.eye_height = frame.eye_height();
  recorder_->on_video_frame(recorded);
}

Expected<std::filesystem::path> SessionRecording::start_recording(const std::filesystem::path& directory) {
  if (session_ == nullptr) return Error{"recording: no session is running"};
  if (recording()) return Error{"recording: already recording"};
  devices::recording::RecorderOptions options;
  options.directory = directory;
  options.dds = session_->options().dds;
  options.master_on_dds = master_on_dds_;
  options.loop_to_wall = [zero = loop_zero_wall_ns_](double loop_t) {
    return zero + static_cast<std::int64_t>(loop_t * 1e9);
  };
  auto started = devices::recording::SessionRecorder::start(options, session_->telemetry());
  if (!started) return Error{"recording " + directory.string() + ": " + started.error().message};
  std::shared_ptr<devices::recording::SessionRecorder> recorder = std::move(started).value();
  {
    const std::lock_guard lock(recorder_mutex_);
    recorder_ = recorder;
    recording_directory_ = directory;
    stopped_reason_.clear();
    recording_started_ns_ = steady_now_ns();
  }
  journal_line(JournalKind::recording, "recording_started", "recording to " + directory.string(),
               {{"directory", directory.string()}, {"session_cycles_before", session_->telemetry().written()}});
  // What the cycles run with, in the bag itself (a replay reads it there).
  for (const auto* entry : {&session_entry_, &config_entry_, &rcm_entries_[0], &rcm_entries_[1], &base_T_cam_entry_}) {
    if (*entry) journal_->append(repeated(**entry));
  }
  if (video_.start) start_video(directory);
  return directory;
}

Expected<std::filesystem::path> SessionRecording::start_recording_in(const std::filesystem::path& parent) {
  std::filesystem::path directory = parent / ("recording-" + local_stamp());
  for (int n = 2; std::filesystem::exists(directory); ++n) {
    directory = parent / ("recording-" + local_stamp() + "-" + std::to_string(n));
  }
  return start_recording(directory);
}

void SessionRecording::stop_recording(const std::string& reason) {
  if (!recording()) return;
  std::string directory;
  {
    const std::lock_guard lock(recorder_mutex_);
    directory = recorder_->status().directory.string();
  }
  // Journalled first, so that the bag holds why it ends.
  journal_line(JournalKind::recording, "recording_stopped",
               "recording to " + directory + " stopped" + (reason.empty() ? "" : ": " + reason),
               {{"directory", directory}, {"reason", reason}});
  bool video_recording = false;
  {
    const std::lock_guard lock(recorder_mutex_);
    video_recording = !video_file_.empty();
  }
  if (video_recording && video_.stop) video_.stop();
  std::shared_ptr<devices::recording::SessionRecorder> recorder;
  {
    const std::lock_guard lock(recorder_mutex_);
    recorder = std::move(recorder_);
    recorder_.reset();
    video_file_.clear();
  }
  recorder->stop();  // outside the lock: the feeds never wait for the bag's close
}

void SessionRecording::poll() {
  std::string why;
  {
    const std::lock_guard lock(recorder_mutex_);
    if (!recorder_) return;
    why = recorder_->status().stopped_reason;
  }
  if (why.empty()) return;
  stop_recording(why);
  const std::lock_guard lock(recorder_mutex_);
  stopped_reason_ = why;
}

bool SessionRecording::recording() const {
  const std::lock_guard lock(recorder_mutex_);
  return recorder_ != nullptr;
}

std::optional<devices::recording::RecorderStatus> SessionRecording::recorder_status() const {
  const std::lock_guard lock(recorder_mutex_);
  if (!recorder_) return std::nullopt;
  return recorder_->status();
}

double SessionRecording::recording_seconds() const {
  const std::lock_guard lock(recorder_mutex_);
  if (!recorder_) return 0.0;
  return static_cast<double>(steady_now_ns() - recording_started_ns_) * 1e-9;
}

std::string SessionRecording::stopped_reason() const {
  const std::lock_guard lock(recorder_mutex_);
  return stopped_reason_;
}

std::string describe_recording(const devices::recording::RecorderStatus& status) {
  std::ostringstream text;
  text << "recording to " << status.directory.string() << ": " << status.messages << " messages, " << status.dropped
       << " dropped";
  if (!status.topics_not_recorded.empty()) text << ", " << status.topics_not_recorded.size() << " topics not recorded";
  if (!status.stopped_reason.empty()) text << " (stopped: " << status.stopped_reason << ")";
  return text.str();
}

}  // namespace lapsurgie::app
