#pragma once
// A recording as the review window and lapsurgie-replay read it back
// (docs/recording.md): plain C++ decoded from the bag's CDR, SI units.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/recording/bag_reader.hpp"
#include "lapsurgie/recording/session_journal.hpp"
#include "lapsurgie/teleop/telemetry.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::devices::recording {

/// One loop cycle: its telemetry (with the inputs it took) and when it ran.
struct RecordedCycle {
  std::int64_t wall_ns = 0;  ///< the cycle's start on the system clock (the bag's time line)
  teleop::TelemetryRecord record;
};

/// One master sample as the loop received it (/lapsurgie/console/master_input).
struct RecordedMasterInput {
  teleop::Arm arm = teleop::Arm::left;
  std::uint64_t index = 0;  ///< 1, 2, … per arm, in posting order
  teleop::MasterSample sample;
};

/// One command as sent on /lapsurgie/<arm>/servo_cp (and its jaw).
struct RecordedCommand {
  teleop::Arm arm = teleop::Arm::left;
  std::int64_t wall_ns = 0;   ///< bag timestamp: when the recorder received it
  std::int64_t stamp_ns = 0;  ///< header stamp: the master sample it realises
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector4d quaternion_xyzw{0.0, 0.0, 0.0, 1.0};
};

/// One decoded stereo frame (/lapsurgie/console/video_frame).
struct RecordedVideoFrame {
  std::int64_t wall_ns = 0;  ///< decoded (system clock)
  std::string file;          ///< relative to the recording: "video_0.mkv"
  std::uint64_t source_sequence = 0;
  std::int64_t pts_ns = 0;   ///< its timestamp in the file
  std::int64_t first_packet_wall_ns = 0;
  bool stamp_valid = false;
  std::int64_t stamp_capture_ns = 0;
  std::uint32_t stamp_frame_index = 0;
  int eye_width = 0, eye_height = 0;
};

/// A task event (/lapsurgie/task/event), for the review's event list.
struct RecordedTaskEvent {
  std::int64_t wall_ns = 0;
  std::string kind, error_type, arm, detail;
  int ring = -1, peg = -1;
};

struct Recording {
  std::filesystem::path directory;
  lapsurgie::recording::BagInfo info;
  std::vector<RecordedCycle> cycles;               ///< in cycle order
  std::vector<RecordedMasterInput> master_inputs;  ///< per arm in index order (interleaved by time)
  std::vector<RecordedCommand> commands;           ///< in time order
  std::vector<lapsurgie::recording::JournalEntry> journal;  ///< in append order
  std::vector<RecordedVideoFrame> video_frames;    ///< in time order
  std::vector<RecordedTaskEvent> task_events;
  /// Messages that did not decode (a torn last transaction cannot leave
  /// any; a foreign bag might): counted and the first few named.
  std::uint64_t undecodable = 0;
  std::vector<std::string> problems;
  [[nodiscard]] std::int64_t start_wall_ns() const { return info.starting_time_ns; }
  [[nodiscard]] std::int64_t end_wall_ns() const { return info.starting_time_ns + info.duration_ns; }
};

}  // namespace lapsurgie::devices::recording
