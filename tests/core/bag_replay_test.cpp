// The replay of a recording (docs/recording.md "Replay"), on a recording
// made the way the console makes one: a real TeleopLoopThread on a manual
// clock, its telemetry ring and its master observer. The script posts from
// the command sink (the loop thread, after each cycle), so every input
// lands in the next cycle's take, whatever the machine's load.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/teleop/config_file.hpp"
#include "lapsurgie/teleop/teleop_loop_thread.hpp"
#include "lapsurgie/tools/bag_replay.hpp"

namespace lapsurgie::tools {
namespace {

using teleop::Arm;
using teleop::index_of;

constexpr std::uint64_t kScriptedCycles = 300;
constexpr std::uint64_t kEngageAt = 10;
constexpr std::uint64_t kMoveFrom = 40;       ///< the master starts moving (sample posted after this cycle)
constexpr std::uint64_t kRcmChangeAt = 150;   ///< a new right RCM calibration mid-run
constexpr std::int64_t kEpochNs = 1'800'000'000'000'000'000;

/// The wrist pose that puts the arm's tip `offset` from its neutral pose.
Eigen::Isometry3d wrist_for_tip_offset(const teleop::TeleopConfig& config, Arm arm, const Eigen::Vector3d& offset) {
  Eigen::Isometry3d base_T_tt = config.arm(arm).base_T_tt_neutral;
  base_T_tt.translation() += offset;
  kinematics::InverseMap inverse(config.arm(arm).profile);
  const auto solved = inverse.solve(base_T_tt, config.arm(arm).base_p_rcm);
  EXPECT_EQ(solved.status, kinematics::Status::ok) << solved.error;
  return solved.base_T_ee.value_or(Eigen::Isometry3d::Identity());
}

teleop::RcmCalibration calibrated(const teleop::TeleopConfig& config, Arm arm) {
  teleop::RcmCalibration calibration;
  calibration.valid = true;
  calibration.base_p_rcm = config.arm(arm).base_p_rcm;
  return calibration;
}

/// The master's pose after cycle k: still, then a slow circle with a turn.
Eigen::Isometry3d master_pose(std::uint64_t k) {
  Eigen::Isometry3d master_T_m = Eigen::Isometry3d::Identity();
  if (k < kMoveFrom) return master_T_m;
  const double s = 0.004 * static_cast<double>(k - kMoveFrom);  // rad of the circle
  master_T_m.translation() = 0.02 * Eigen::Vector3d(std::sin(s), 1.0 - std::cos(s), 0.3 * std::sin(2 * s));
  master_T_m.linear() = Eigen::AngleAxisd(0.5 * s, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return master_T_m;
}

struct MadeRecording {
  BagReplayInput input;
  std::uint64_t first_moving_cycle = 0;  ///< the first cycle whose left tip moved
  double first_moving_t = 0.0;
  std::size_t left_published = 0;
};

/// Runs the console's loop on a scripted master and keeps what the recorder keeps.
MadeRecording make_recording() {
  const teleop::TeleopConfig& config = teleop::default_config();
  teleop::ManualClock clock(0.0);
  std::array<MasterStream, 2> master;
  std::vector<RecordedServo> servo;
  std::atomic<bool> done{false};
  std::uint64_t k = 0;
  // The robot is not at the neutral pose: engaging anchors at its measured tip.
  Eigen::Isometry3d left_measured = wrist_for_tip_offset(config, Arm::left, Eigen::Vector3d(0.006, -0.004, 0.005));
  teleop::TeleopLoopThread* loop_ptr = nullptr;
  teleop::TeleopLoopThread loop(config, clock, [&](const teleop::CycleResult& result) {
    teleop::TeleopLoopThread& self = *loop_ptr;
    if (k >= kScriptedCycles) {
      done = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));  // idle until stopped
      return;
    }
    // What the console sends on servo_cp; the robot follows it ("measured = last command").
    for (Arm arm : teleop::kArms) {
      const teleop::ArmCycle& out = result.arm(arm);
      if (!out.published) continue;
      RecordedServo message{arm, out.master_stamp_ns, {}, {}};
      teleop::store_pose(out.base_T_ee, message.position, message.quaternion_xyzw);
      servo.push_back(message);
    }
    if (result.arm(Arm::left).published) left_measured = result.arm(Arm::left).base_T_ee;
    const double now = self.now();
    self.post_measured_state(Arm::left, now, left_measured);
    if (k % 7 != 3) self.post_measured_state(Arm::right, now);
    // Master samples: one a cycle, sometimes two, sometimes none.
    const int samples = k % 11 == 5 ? 2 : (k % 13 == 7 ? 0 : 1);
    for (int n = 0; n < samples; ++n) {
      for (Arm arm : teleop::kArms) {
        teleop::MasterSample sample{now, master_pose(k), 0.2 + 0.1 * std::sin(0.01 * static_cast<double>(k))};
        sample.stamp_ns = kEpochNs + static_cast<std::int64_t>(k) * 2'000'000 + n;
        self.post_master_sample(arm, sample);
      }
    }
    self.post_frame_presented();
    if (k == kEngageAt) self.post_engage(Arm::left, true);
    if (k == 100) self.post_pedals(teleop::Pedals{true, true, false});   // clutch
    if (k == 120) self.post_pedals(teleop::Pedals{false, true, false});  // and release
    if (k == kRcmChangeAt) self.post_rcm_calibration(Arm::right, calibrated(config, Arm::right));
    ++k;
  });
  loop_ptr = &loop;
  loop.set_master_sample_observer([&](Arm arm, std::uint64_t index, const teleop::MasterSample& sample) {
    EXPECT_TRUE(master[index_of(arm)].put(index, sample)) << "each number once";
  });
  // As the console's session: before start, the robot, pedals and calibrations.
  loop.post_robot_operating_state(teleop::RobotOperatingState::enabled);
  loop.post_pedals(teleop::Pedals{false, true, false});
  for (Arm arm : teleop::kArms) loop.post_rcm_calibration(arm, calibrated(config, arm));
  loop.start();
  while (!done) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  loop.stop();

  MadeRecording made;
  std::uint64_t cursor = 0;
  std::vector<teleop::TelemetryRecord> records;
  EXPECT_EQ(loop.telemetry().read_since(cursor, records), 0u) << "the ring must hold the whole run";
  made.input.config = config;
  for (Arm arm : teleop::kArms) made.input.rcm_before_start[index_of(arm)] = calibrated(config, arm);
  if (config.video.enabled && config.video.hold_when_lost) made.input.video_hold_after = config.video.hold_after;
  made.input.cycles = records;
  made.input.master = master;
  made.input.servo = servo;
  made.input.rcm_changes.push_back(RcmChange{Arm::right, -1.0, calibrated(config, Arm::right)});
  std::optional<Eigen::Vector3d> previous_tip;
  for (const teleop::TelemetryRecord& record : records) {
    const teleop::ArmTelemetry& left = record.arms[index_of(Arm::left)];
    if (!left.published) continue;
    ++made.left_published;
    const Eigen::Vector3d tip(left.command_tt_position[0], left.command_tt_position[1], left.command_tt_position[2]);
    if (previous_tip && made.first_moving_cycle == 0 && (tip - *previous_tip).norm() > 1e-12) {
      made.first_moving_cycle = record.cycle;
      made.first_moving_t = record.t;
    }
    previous_tip = tip;
  }
  return made;
}

const MadeRecording& recording() {
  static const MadeRecording made = make_recording();
  return made;
}

bool has_warning(const BagReplayReport& report, const std::string& part) {
  for (const std::string& warning : report.warnings) {
    if (warning.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST(BagReplay, TheRecordingExercisesEngagedMotionAndTheInputs) {
  const MadeRecording& made = recording();
  ASSERT_GE(made.input.cycles.size(), kScriptedCycles);
  EXPECT_EQ(made.input.cycles.front().cycle, 0u);
  EXPECT_GT(made.left_published, 200u) << "the left arm must be engaged most of the run";
  EXPECT_GT(made.first_moving_cycle, kMoveFrom);
  bool clutched = false, rcm_mid_run = false;
  for (const teleop::TelemetryRecord& record : made.input.cycles) {
    clutched = clutched || record.arms[index_of(Arm::left)].state == teleop::ArmState::clutched;
    rcm_mid_run = rcm_mid_run || (record.cycle > 0 && record.inputs.arms[index_of(Arm::right)].rcm_calibration);
  }
  EXPECT_TRUE(clutched);
  EXPECT_TRUE(rcm_mid_run);
  EXPECT_TRUE(made.input.cycles.front().inputs.arms[0].rcm_calibration) << "the before-start calibration";
}

TEST(BagReplay, TheSameCoreReplaysTheRecordingWithoutDivergence) {
  const BagReplayReport report = replay_bag(recording().input);
  EXPECT_EQ(report.cycles, recording().input.cycles.size());
  EXPECT_EQ(report.compared, report.cycles);
  EXPECT_FALSE(report.diverged()) << to_json(report).dump(2);
  EXPECT_FALSE(report.first_divergence.has_value());
  EXPECT_EQ(report.state_mismatches, 0u);
  EXPECT_LE(report.max_position, 1e-9);
  EXPECT_TRUE(report.warnings.empty()) << to_json(report).dump(2);
  EXPECT_GT(report.servo_checked, 200u);
  EXPECT_EQ(report.servo_matched, report.servo_checked);
  EXPECT_EQ(report.servo_without_command, 0u);
  const nlohmann::json json = to_json(report);
  EXPECT_TRUE(json.at("first_divergence").is_null());
  EXPECT_EQ(json.at("servo_cp").at("matched"), report.servo_checked);
  EXPECT_EQ(json.at("divergent_cycles"), 0);
}

TEST(BagReplay, AnotherMotionScaleDivergesWhereTheEngagedArmFirstMoved) {
  BagReplayInput input = recording().input;
  input.config.scale = 0.4;  // the recording ran at the shipped 0.2
  ASSERT_NE(input.config.scale, recording().input.config.scale);
  const BagReplayReport report = replay_bag(input);
  ASSERT_TRUE(report.diverged());
  ASSERT_TRUE(report.first_divergence.has_value());
  const BagReplayDivergence& first = *report.first_divergence;
  EXPECT_EQ(first.cycle, recording().first_moving_cycle);
  EXPECT_DOUBLE_EQ(first.t, recording().first_moving_t);
  EXPECT_EQ(first.arm, Arm::left);
  EXPECT_TRUE(first.field == "wrist_position" || first.field == "tip_position") << first.field;
  ASSERT_TRUE(first.difference.has_value());
  EXPECT_GT(*first.difference, 1e-9);
  EXPECT_GT(report.max_position, 1e-4) << "twice the motion, over centimetres of master travel";
  EXPECT_LT(report.servo_matched, report.servo_checked) << "the sent commands differ as the telemetry does";
  EXPECT_TRUE(report.warnings.empty()) << "a divergence is no disagreement of the bag with itself";
  const nlohmann::json json = to_json(report);
  EXPECT_EQ(json.at("first_divergence").at("arm"), "left");
  EXPECT_EQ(json.at("first_divergence").at("cycle"), recording().first_moving_cycle);
}

TEST(BagReplay, AMissingMasterSampleIsWarnedAbout) {
  BagReplayInput input = recording().input;
  MasterStream& left = input.master[index_of(Arm::left)];
  ASSERT_EQ(left.first, 1u);
  ASSERT_GT(left.samples.size(), 120u);
  left.samples[99].reset();  // sample number 100, while the arm moves
  const BagReplayReport report = replay_bag(input);
  EXPECT_TRUE(has_warning(report, "left master sample(s) of")) << to_json(report).dump(2);
  EXPECT_TRUE(has_warning(report, "not in the recording"));
}

TEST(BagReplay, AServoCpMessageThatIsNoReplayedCommandIsWarnedAbout) {
  BagReplayInput input = recording().input;
  ASSERT_GT(input.servo.size(), 100u);
  input.servo[100].position[0] += 1e-3;
  const BagReplayReport report = replay_bag(input);
  EXPECT_FALSE(report.diverged()) << "the telemetry still agrees";
  EXPECT_EQ(report.servo_matched + 1, report.servo_checked);
  EXPECT_TRUE(has_warning(report, "1 servo_cp message(s) differ")) << to_json(report).dump(2);
}

TEST(BagReplay, AMasterStreamFindsItsSamplesByNumberFromAnyFirst) {
  MasterStream stream;
  teleop::MasterSample sample;
  sample.stamp_ns = 7;
  EXPECT_TRUE(stream.put(1'000'000, sample));
  EXPECT_EQ(stream.first, 1'000'000u);
  EXPECT_EQ(stream.samples.size(), 1u) << "a late first number costs nothing";
  sample.stamp_ns = 5;
  EXPECT_TRUE(stream.put(999'998, sample));
  EXPECT_EQ(stream.first, 999'998u);
  EXPECT_FALSE(stream.put(1'000'000, sample)) << "a number stored twice";
  ASSERT_NE(stream.find(999'998), nullptr);
  EXPECT_EQ(stream.find(999'998)->stamp_ns, 5);
  EXPECT_EQ(stream.find(999'999), nullptr);
  EXPECT_EQ(stream.find(1'000'001), nullptr);
  EXPECT_EQ(stream.find(1), nullptr);
}

TEST(BagReplay, AnRcmCalibrationWithoutJournalContentIsWarnedAbout) {
  BagReplayInput input = recording().input;
  input.rcm_changes.clear();
  const BagReplayReport report = replay_bag(input);
  EXPECT_TRUE(has_warning(report, "right RCM calibration applied at cycle")) << to_json(report).dump(2);
  EXPECT_FALSE(report.diverged()) << "the same port again: nothing changes";
}

TEST(BagReplay, AnInternalErrorIsReplayedAsALatchWithAWarning) {
  BagReplayInput input = recording().input;
  // The recorded loop had no internal error: one injected into the inputs
  // alone must fault the replay (the recorded cycles did not), and be warned.
  teleop::TelemetryRecord& record = input.cycles.at(200);
  record.inputs.internal_error = true;
  record.inputs.internal_error_t = record.t;
  const BagReplayReport report = replay_bag(input);
  EXPECT_TRUE(has_warning(report, "internal_error latched at cycle 200"));
  ASSERT_TRUE(report.first_divergence.has_value());
  EXPECT_EQ(report.first_divergence->cycle, 200u);
  EXPECT_EQ(report.first_divergence->field, "state");
  EXPECT_EQ(report.first_divergence->replayed, "fault");
}

TEST(BagReplay, ARecordingThatStartsMidSessionIsWarnedAbout) {
  BagReplayInput input = recording().input;
  input.cycles.erase(input.cycles.begin(), input.cycles.begin() + 5);  // before the engage
  for (MasterStream& stream : input.master) {
    // As the recorder keeps them: numbered from the first one it heard.
    stream.samples.erase(stream.samples.begin(), stream.samples.begin() + 4);
    stream.first = 5;
  }
  input.rcm_before_start = {};
  const BagReplayReport report = replay_bag(input);
  EXPECT_TRUE(has_warning(report, "starts at loop cycle 5"));
  EXPECT_FALSE(has_warning(report, "left master sample(s) of 1")) << "samples before it are not missing";
}

}  // namespace
}  // namespace lapsurgie::tools
