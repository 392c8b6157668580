#pragma once
// The JSON report lapsurgie-sim writes at exit (--report FILE).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/sim/patient_simulator.hpp"
#include "lapsurgie/teleop/fixed_rate_loop.hpp"
#include "sim_options.hpp"
#include "task_event_relay.hpp"
#include "video_stream.hpp"

namespace lapsurgie::app {

/// What the run was, besides the simulator's own state and statistics.
struct RunSummary {
  const SimOptions* options = nullptr;
  std::string trainer_source;
  std::string profile_source;
  double duration = 0.0;                   ///< s
  std::string stop_reason;                 ///< "SIGINT", "SIGTERM", "run-for"
  const teleop::LoopStatistics* loop = nullptr;
  bool realtime = false;
  std::uint64_t measured_published = 0;    ///< per-arm measured-state publications
  std::uint64_t operating_state_published = 0;
  std::uint64_t mailbox_dropped = 0;
  std::uint64_t link_servo_received = 0;   ///< as the DDS link counted them
  int matched_command_writers = 0;
  int matched_measured_readers = 0;
  std::uint64_t link_rejected = 0;         ///< messages the link could not pass on
  std::string base_frame = "base";                  ///< frame_id of servo_cp and measured_cp
  std::uint64_t second_writers_refused = 0;         ///< writers not of the commanding console
  std::uint64_t second_writer_samples_dropped = 0;  ///< their samples
  const VideoStream* video = nullptr;      ///< stopped; none: no stream ("video": null)
  const VideoStream* calib_camera = nullptr;  ///< stopped; none: "calibration_camera_video": null
  const TaskTally* task = nullptr;  ///< the task's events (docs/study.md); none: "task": null
  devices::dds::TaskEventPublisherStatistics task_link;  ///< their publication
};

nlohmann::ordered_json make_sim_report(const sim::PatientSimulator& simulator,
                                       const RunSummary& run);

/// Writes the report, indented; the error names the file.
Expected<bool> write_sim_report(const nlohmann::ordered_json& report,
                                const std::filesystem::path& file);

}  // namespace lapsurgie::app
