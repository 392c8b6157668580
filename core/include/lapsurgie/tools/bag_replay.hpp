#pragma once
// `lapsurgie-replay --bag DIR` (docs/recording.md "Replay"): a recording's
// loop cycles run again through TeleopCycle — exactly the console's code —
// each cycle fed what its CycleInputs say it took, in the order the loop
// thread applies them, with the recorded master samples by index. Every
// cycle's state and command is compared with the recorded telemetry; the
// report says where they first differ and what could not be replayed
// exactly. Plain C++: no Qt, no DDS (the app reads the bag).

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/recording/session_journal.hpp"
#include "lapsurgie/teleop/config.hpp"
#include "lapsurgie/teleop/rcm_calibration.hpp"
#include "lapsurgie/teleop/telemetry.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::tools {

/// A calibration the journal says was posted while the loop ran.
struct RcmChange {
  teleop::Arm arm = teleop::Arm::left;
  double loop_t = -1.0;  ///< s, loop clock (< 0: not known)
  teleop::RcmCalibration calibration;
};

/// A wrist command as sent on /lapsurgie/<arm>/servo_cp: its header stamp is
/// the master sample it realises (ArmTelemetry::master_stamp_ns).
struct RecordedServo {
  teleop::Arm arm = teleop::Arm::left;
  std::int64_t stamp_ns = 0;
  std::array<double, 3> position{};
  std::array<double, 4> quaternion_xyzw{0.0, 0.0, 0.0, 1.0};
};

/// One arm's master samples by their running number (1, 2, … as posted):
/// number first + i at [i]; nullopt: not in the recording.
struct MasterStream {
  std::uint64_t first = 1;
  std::vector<std::optional<teleop::MasterSample>> samples;
  /// Sample number `index`, if recorded.
  [[nodiscard]] const teleop::MasterSample* find(std::uint64_t index) const {
    if (index < first || index - first >= samples.size() || !samples[index - first]) return nullptr;
    return &*samples[index - first];
  }
  /// Stores sample number `index` (≥ 1); false: it was there already (replaced).
  bool put(std::uint64_t index, const teleop::MasterSample& sample);
};

struct BagReplayInput {
  teleop::TeleopConfig config;
  /// Posted before the loop started (journal: before_start true). The loop
  /// applies them in its first take (that record's rcm_calibration flag).
  std::array<std::optional<teleop::RcmCalibration>, 2> rcm_before_start;
  std::optional<Eigen::Isometry3d> base_T_cam_before_start;
  /// Video supervision as the loop had it (none: off).
  std::optional<double> video_hold_after;
  std::vector<teleop::TelemetryRecord> cycles;  ///< in cycle order
  std::array<MasterStream, 2> master;  ///< by index_of(arm)
  /// Later rcm_calibration entries in journal order: each rcm_calibration
  /// flag of an arm takes the next one of that arm.
  std::vector<RcmChange> rcm_changes;
  /// The servo_cp messages, a check: each should be a replayed command of its stamp.
  std::vector<RecordedServo> servo;
  /// What the conversion found inexact (carried into the report's warnings).
  std::vector<std::string> warnings;
};

/// Differences up to these count as equal (the replay is deterministic; the
/// poses travel as quaternions, so a measured pose comes back to 1e-16).
struct BagReplayTolerances {
  double position = 1e-9;  ///< m
  double rotation = 1e-8;  ///< rad
  double jaw = 1e-9;       ///< rad
};

struct BagReplayDivergence {
  double t = 0.0;           ///< s, loop clock
  std::uint64_t cycle = 0;  ///< the loop's cycle index
  teleop::Arm arm = teleop::Arm::left;
  /// state, published, wrist_position, wrist_rotation, tip_position, tip_rotation, jaw
  std::string field;
  nlohmann::json recorded;
  nlohmann::json replayed;
  std::optional<double> difference;  ///< m or rad; none for state and published
};

struct BagReplayReport {
  std::size_t cycles = 0;    ///< recorded cycles
  std::size_t compared = 0;  ///< cycles replayed and compared
  std::size_t divergent_cycles = 0;
  std::optional<BagReplayDivergence> first_divergence;
  double max_position = 0.0;  ///< m, wrist and tip, over cycles where both published
  double max_rotation = 0.0;  ///< rad
  double max_jaw = 0.0;       ///< rad
  std::size_t state_mismatches = 0;  ///< arm-cycles whose state or published differ
  /// The servo_cp check: messages with a stamp, those equal to a replayed
  /// command of that stamp, and those no replayed command has the stamp of.
  std::size_t servo_checked = 0;
  std::size_t servo_matched = 0;
  std::size_t servo_without_command = 0;
  std::vector<std::string> warnings;
  [[nodiscard]] bool diverged() const { return divergent_cycles > 0; }
};

BagReplayReport replay_bag(const BagReplayInput& input, const BagReplayTolerances& tolerances = {});

/// {"cycles", "compared", "divergent_cycles", "first_divergence" | null,
///  "max_difference": {"position_m", "rotation_rad", "jaw_rad"}, "state_mismatches",
///  "servo_cp": {"checked", "matched", "without_command"}, "warnings"}.
nlohmann::json to_json(const BagReplayReport& report);

/// What the journal says about how the loop was set up, for BagReplayInput.
struct BagReplaySetup {
  teleop::TeleopConfig config;
  std::array<std::optional<teleop::RcmCalibration>, 2> rcm_before_start;
  std::optional<Eigen::Isometry3d> base_T_cam_before_start;
  std::optional<double> video_hold_after;
  std::vector<RcmChange> rcm_changes;
  std::vector<std::string> warnings;
};

/// Reads config_in_use (parse_config of its text, then loop_rate_hz and
/// video_hold_after_s from its detail) and the calibration entries.
/// `config_override`: use this configuration's content instead of the
/// journal's (the rate and video hold in use still come from the journal).
/// An error names the entry and the rule (no config_in_use and no override,
/// a text that does not parse, a malformed calibration).
Expected<BagReplaySetup> setup_from_journal(const std::vector<recording::JournalEntry>& journal,
                                            const std::optional<teleop::TeleopConfig>& config_override);

}  // namespace lapsurgie::tools
