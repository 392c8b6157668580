#pragma once
// Records a console session into a rosbag2 directory (docs/recording.md):
// every DDS topic the console publishes and receives (read by readers of its
// own on the session's participant, so payloads are the CDR on the wire),
// the loop's telemetry (read from the telemetry ring), the master samples as
// the loop received them, the journal and the video frames' times.
//
// Threads: the on_* feeds are called from any thread (the loop's master
// observer, the journal, the video source) and never block: they queue into
// a bounded queue (a full queue drops and counts). One writer thread of the
// recorder's own drains the queue and the telemetry ring and writes the bag
// (core's BagWriter), committing every 200 ms. Nothing here runs on the
// loop thread. A full disk or a write error stops the recording (status()
// says why, on_stopped hears it once); the session never notices.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/devices/recording/recording_types.hpp"
#include "lapsurgie/recording/session_journal.hpp"
#include "lapsurgie/teleop/teleop_loop_thread.hpp"

namespace lapsurgie::devices::recording {

struct RecorderOptions {
  std::filesystem::path directory;  ///< the bag directory (created; must not exist or be empty)
  std::uint64_t max_file_bytes = 512ull * 1024 * 1024;  ///< per .db3 file, then split
  std::uint64_t min_free_bytes = 256ull * 1024 * 1024;  ///< stop before the disk is this full
  dds::DdsSettings dds;  ///< the session's: the participant and topic names to read
  /// True with a DDS master (dVRK): its topics are read on DDS. False (demo,
  /// script, interactive master: no master on DDS): the recorder writes
  /// /MTML/measured_cp and /MTML/gripper/measured_js itself from the master
  /// inputs, so the bag holds the master stream either way.
  bool master_on_dds = false;
  /// Maps the loop clock to the system clock: the telemetry's header stamps
  /// and bag times are loop_to_wall(t).
  std::function<std::int64_t(double loop_t)> loop_to_wall;
  /// Messages the feeds may queue ahead of the writer thread; beyond: dropped.
  std::size_t queue_capacity = 65536;
};

struct RecorderStatus {
  bool recording = false;
  std::filesystem::path directory;
  std::uint64_t messages = 0;   ///< written to the bag
  std::uint64_t dropped = 0;    ///< queue full or telemetry overwritten before it was read
  std::uint64_t bytes = 0;      ///< payload bytes written
  std::map<std::string, std::uint64_t> per_topic;  ///< messages written, by topic
  std::vector<std::string> topics_not_recorded;    ///< "<topic>: <why>" (a DDS reader refused …)
  std::string stopped_reason;   ///< empty while recording / after a normal stop
  std::string video_file;       ///< the current video file ("" when no H.264 is recorded)
  double writer_cpu_seconds = 0.0;  ///< CPU time of the writer thread so far (its cost: bench/recorder_bench.cpp)
};

class SessionRecorder {
 public:
  /// Opens the bag, creates the DDS readers and starts the writer thread.
  /// `telemetry` must outlive the recorder (the session's loop ring).
  static Expected<std::unique_ptr<SessionRecorder>> start(RecorderOptions options,
                                                          const teleop::TeleopLoopThread::Telemetry& telemetry);
  ~SessionRecorder();  ///< stop()
  SessionRecorder(const SessionRecorder&) = delete;
  SessionRecorder& operator=(const SessionRecorder&) = delete;

  // ---- feeds: any thread, never blocking ------------------------------------
  /// The loop's master observer (TeleopLoopThread::set_master_sample_observer).
  void on_master_input(teleop::Arm arm, std::uint64_t index, const teleop::MasterSample& sample);
  void on_journal(const lapsurgie::recording::JournalEntry& entry);
  void on_video_frame(const RecordedVideoFrame& frame);
  /// Called once, on the writer thread, when the recording stops by itself.
  void set_on_stopped(std::function<void(const std::string& why)> on_stopped);

  /// Writes what is queued, closes the DDS readers and the bag (metadata.yaml final). Idempotent.
  void stop();
  [[nodiscard]] RecorderStatus status() const;

 private:
  struct Impl;
  explicit SessionRecorder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lapsurgie::devices::recording
