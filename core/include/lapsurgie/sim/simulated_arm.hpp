#pragma once
// One patient-side arm of the simulator: a robot wrist that follows servo_cp
// (ArmFollower), the instrument it holds through its port
// (SimulatedInstrument), the jaw's servo finger (JawServo) and what happened
// (ArmStatistics). A step the instrument chain cannot take is not taken: the
// arm keeps its last valid pose and reports it once per episode.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/kinematics/instrument_profile.hpp"
#include "lapsurgie/math/rotations.hpp"
#include "lapsurgie/sim/arm_follower.hpp"
#include "lapsurgie/sim/arm_statistics.hpp"
#include "lapsurgie/sim/commands.hpp"
#include "lapsurgie/sim/jaw_servo.hpp"
#include "lapsurgie/sim/simulated_instrument.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::sim {

struct ArmOptions {
  FollowerLimits follower;
  double jaw_speed = math::deg_to_rad(360.0);  ///< rad/s of the servo finger
  /// The frame servo_cp must be in (lapsurgie-sim --base-frame; DdsSettings::base_frame).
  std::string base_frame = "base";
};

/// The joints of measured_js: the instrument chain's coordinates (the
/// simulator has no humanoid arm joints): θ1, θ2 (rad), insertion (m), jaw (rad).
inline constexpr std::array<const char*, 4> kJointNames{"theta1", "theta2", "insertion", "jaw"};

/// Names of the events an arm reports besides its follower's.
namespace arm_events {
inline constexpr const char* command_refused = "command_refused";
inline constexpr const char* pose_impossible = "pose_impossible";  ///< a step was refused
inline constexpr const char* pose_possible = "pose_possible";      ///< moving again
}  // namespace arm_events

struct ArmOutput {
  double t = 0.0;               ///< s, on the simulator's clock
  InstrumentPose instrument;    ///< wrist, handle, tip, shaft, θ1, θ2, insertion
  double jaw = 0.0;             ///< rad
  bool holding = true;          ///< no command to follow (none yet, timeout or disabled)
  bool blocked = false;         ///< the last step was refused (impossible pose)

  /// In the order of kJointNames.
  [[nodiscard]] std::array<double, 4> joint_positions() const {
    return {instrument.theta1, instrument.theta2, instrument.insertion, jaw};
  }
};

class SimulatedArm {
 public:
  /// An arm at rest with its tip at `base_T_tt_start` (the wrist pose the
  /// inverse map gives, which must have status ok), jaw closed, at time `t`.
  static Expected<SimulatedArm> create(teleop::Arm arm, const kinematics::InstrumentProfile& profile,
                                       const Eigen::Vector3d& base_p_rcm,
                                       const Eigen::Isometry3d& base_T_tt_start,
                                       const ArmOptions& options, double t);

  /// Validates and takes a servo_cp; returns why it was refused, if it was.
  std::optional<std::string> command(const ServoCpCommand& command,
                                     std::vector<teleop::Event>& events);
  /// Counts a servo_cp that is refused for a reason outside the arm (e.g. the robot is disabled).
  void refuse(const ServoCpCommand& command, const std::string& why,
              std::vector<teleop::Event>& events);
  /// Validates and takes a jaw opening; returns why it was refused, if it was.
  std::optional<std::string> command_jaw(const JawCommand& command,
                                         std::vector<teleop::Event>& events);
  /// Counts a refused jaw command (reason outside the arm).
  void refuse_jaw(const JawCommand& command, const std::string& why,
                  std::vector<teleop::Event>& events);

  /// Stops following until the next command (the robot was disabled).
  void hold(double t);
  /// Advances to `t`.
  void step(double t, std::vector<teleop::Event>& events);
  /// Advances to `t` with the wrist where a joint-level robot put it (the
  /// simulated G1), instead of following servo_cp. Returns false, keeping
  /// the last pose, when the instrument chain cannot take that wrist pose.
  bool drive(const Eigen::Isometry3d& base_T_ee, double t, std::vector<teleop::Event>& events);

  [[nodiscard]] teleop::Arm arm() const { return arm_; }
  [[nodiscard]] const ArmOutput& output() const { return output_; }
  [[nodiscard]] const ArmStatistics& statistics() const { return statistics_; }
  [[nodiscard]] const ArmFollower& follower() const { return follower_; }
  [[nodiscard]] const SimulatedInstrument& instrument() const { return instrument_; }

 private:
  SimulatedArm(teleop::Arm arm, SimulatedInstrument instrument, const InstrumentPose& start,
               const ArmOptions& options, double t);
  void count_servo(const ServoCpCommand& command);
  void report_refusal(double t, const std::string& what, const std::string& why,
                      std::vector<teleop::Event>& events);
  void record(const InstrumentPose& pose);
  bool move_wrist(const Eigen::Isometry3d& proposal, double t, std::vector<teleop::Event>& events);

  teleop::Arm arm_;
  SimulatedInstrument instrument_;
  ArmFollower follower_;
  JawServo jaw_;
  std::string base_frame_;
  ArmOutput output_;
  ArmStatistics statistics_;
};

}  // namespace lapsurgie::sim
