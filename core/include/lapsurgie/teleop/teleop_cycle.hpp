#pragma once
// One teleoperation cycle for both arms (architecture.md "Data flow"):
//   master sample → validation → mapping (clutch anchoring, scale) → speed
//   limit → inverse mapping → supervisor decision → command
// The console loop, the replay tool and the tests all run exactly this code.
// Inputs arrive through the on_* / set_* calls between cycles; step(t) runs
// a cycle at loop time t. Single-threaded: the loop owns it.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/teleop/config.hpp"
#include "lapsurgie/teleop/grasper.hpp"
#include "lapsurgie/teleop/master_mapping.hpp"
#include "lapsurgie/teleop/rcm_calibration.hpp"
#include "lapsurgie/teleop/sample_queue.hpp"
#include "lapsurgie/teleop/speed_limiter.hpp"
#include "lapsurgie/teleop/supervisor.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::teleop {

/// What one arm did in one cycle.
struct ArmCycle {
  ArmState state = ArmState::disabled;
  bool published = false;  ///< a command goes out this cycle
  bool fresh = false;      ///< it is this cycle's solution (false: re-published hold)
  /// Valid when published: the commanded wrist pose, tip target and jaw.
  Eigen::Isometry3d base_T_ee = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d base_T_tt = Eigen::Isometry3d::Identity();
  double jaw = 0.0;  ///< rad
  double theta1 = 0.0;
  double theta2 = 0.0;
  /// This cycle's inverse mapping, when one ran (engaged).
  std::optional<kinematics::Status> inverse_status;
  double insertion = 0.0;
  double position_residual = 0.0;
  double orientation_residual = 0.0;
  bool speed_clamped = false;
  /// The last stage clamped the wrist step (the published pose is the clamped one).
  bool step_clamped = false;
  /// The master's gripper was stale: the jaw kept its last command.
  bool jaw_held = false;
  /// Source stamp (ns) of the master sample behind the published command (0: none).
  std::int64_t master_stamp_ns = 0;
  /// Measured wrist pose against the last command, when both exist.
  std::optional<double> tracking_position_error;     ///< m
  std::optional<double> tracking_orientation_error;  ///< rad
  /// The orientation mapping's mode (absolute waits for alignment).
  OrientationMode orientation_mode = OrientationMode::relative;
  bool master_fresh = false;
  bool robot_link_up = false;
  /// Age of the newest accepted master sample and of the newest measured
  /// robot state at this cycle, s (none before the first).
  std::optional<double> master_age;
  std::optional<double> measured_age;
};

struct CycleResult {
  double t = 0.0;
  std::array<ArmCycle, 2> arms;
  std::vector<Event> events;  ///< in order; arm-less events are console-wide
  ConsoleState console;       ///< the supervisor's console-wide view after this cycle
  [[nodiscard]] const ArmCycle& arm(Arm a) const { return arms[index_of(a)]; }
};

class TeleopCycle {
 public:
  /// The configuration must be valid (parse_config checks it); each arm
  /// starts from its neutral tip pose. The RCM of the configuration counts
  /// as a valid calibration until set_rcm_calibration says otherwise (the
  /// offline tools and tests run on it; the console always sets it from its
  /// calibration files before the first cycle).
  explicit TeleopCycle(const TeleopConfig& config);

  // ---- inputs, between cycles ------------------------------------------------
  /// Every sample is validated in the next step, in arrival order.
  void on_master_sample(Arm arm, const MasterSample& sample);
  void set_pedals(const Pedals& pedals);
  void request_engage(Arm arm, bool engage);
  void acknowledge();
  /// A measured robot state for the arm arrived at loop time `t`, with the
  /// measured wrist pose when the robot reports one (validated by the
  /// caller). Engaging anchors at the measured tip, so a robot that is not
  /// where the console last sent it is never jumped back (a restarted
  /// simulator, a robot moved by hand).
  void on_measured_state(Arm arm, double t,
                         const std::optional<Eigen::Isometry3d>& base_T_ee = std::nullopt);
  /// The transport reports the arm's link lost at `t` (missed DDS deadline).
  void on_robot_link_lost(Arm arm, double t);
  void set_robot_operating_state(RobotOperatingState state);
  /// CRTK is_homed / is_busy (not homed or busy: not READY).
  void set_robot_readiness(bool is_homed, bool is_busy);
  /// Video supervision (Supervisor::set_video_supervision): off unless the
  /// owner turns it on; the console's loop does from its configuration.
  void set_video_supervision(std::optional<double> hold_after);
  /// A new endoscope frame reached the surgeon at loop time t (video_lost).
  void note_frame_presented(double t);
  /// A failure outside the cycle's checks: both arms latch internal_error.
  void report_internal_error(std::string_view what, double t);
  /// A second writer on a master topic of `arm` (nullopt: both): Supervisor::report_master_second_writer.
  void report_master_second_writer(std::optional<Arm> arm, std::string_view what, double t);
  /// Changes the motion scale for both arms without a jump (re-anchors).
  /// Returns false (and changes nothing) outside the range 0.05–1.
  bool set_scale(double scale);
  /// Requests (true) or drops absolute orientation for both arms; when
  /// requested it engages only once master and tip agree (teleop.md).
  void set_absolute_orientation(bool requested);

  /// The arm's RCM calibration. Valid: its port replaces the arm's RCM (an
  /// engaged or clutched arm is disengaged first: the same tip target at
  /// another RCM would move the wrist). Not valid: the arm is disabled and
  /// the reason is what the supervisor says when asked to engage.
  void set_rcm_calibration(Arm arm, const RcmCalibration& calibration);
  /// A new endoscope registration (base_T_cam): engaged or clutched arms are
  /// disengaged (the view mapping changes); the next engage anchors with it.
  /// Returns false (and changes nothing) for a non-finite or non-rigid pose.
  bool set_base_T_cam(const Eigen::Isometry3d& base_T_cam);

  /// Runs one cycle at loop time t.
  CycleResult step(double t);
  /// The same into `out`, which keeps its events' capacity: with a result
  /// from prepared_result() the cycle allocates nothing (docs/teleop.md
  /// "The loop thread"; the loop thread's way).
  void step(double t, CycleResult& out);
  /// A result whose events can hold a cycle's worth without allocating.
  [[nodiscard]] static CycleResult prepared_result();

  [[nodiscard]] const Supervisor& supervisor() const { return supervisor_; }
  [[nodiscard]] const TeleopConfig& config() const { return config_; }
  /// The pedals as last set (before the camera pedal counts as a clutch).
  [[nodiscard]] const Pedals& pedals() const { return pedals_; }
  /// The current tip target of the arm (the last published, or neutral).
  [[nodiscard]] const Eigen::Isometry3d& tip_target(Arm arm) const {
    return arms_[index_of(arm)].base_T_tt;
  }

 private:
  struct ArmPipeline {
    ArmPipeline(const TeleopConfig& config, const ArmConfig& arm);
    const ArmConfig* arm_config;
    kinematics::InverseMap inverse_map;
    MasterMapping mapping;
    SpeedLimiter speed_limiter;
    Grasper grasper;
    SampleQueue pending_samples;                  ///< received, not yet validated
    std::optional<MasterSample> master;           ///< the latest accepted sample
    Eigen::Isometry3d base_T_tt;                  ///< last published tip target
    std::optional<Eigen::Isometry3d> base_T_h1;   ///< last published handle pose (seed)
    std::optional<Eigen::Isometry3d> base_T_ee;   ///< last published wrist pose
    std::optional<Eigen::Isometry3d> measured_base_T_ee;  ///< latest measured wrist pose
    bool measured_pose_judged = true;             ///< judge_measured_pose saw the latest
    EventText engage_geometry_problem;            ///< what the supervisor was last told
    double jaw = 0.0;                             ///< last published jaw
    std::int64_t master_stamp_ns = 0;             ///< source stamp of the last fresh command
  };

  void reanchor(ArmPipeline& arm, double t);
  /// First-engage check of the measured wrist against the port (a problem
  /// string, empty when it may be engaged from), told to the supervisor.
  void judge_measured_pose(Arm arm);
  void anchor_at_measured_tip(ArmPipeline& arm);
  static void track(const ArmPipeline& arm, ArmCycle& out);
  ArmCycle run_arm(Arm arm, const ArmEdges& edges, double t);

  TeleopConfig config_;
  Pedals pedals_;
  Supervisor supervisor_;
  std::array<ArmPipeline, 2> arms_;
};

}  // namespace lapsurgie::teleop
