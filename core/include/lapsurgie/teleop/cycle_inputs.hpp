#pragma once
// What one loop cycle took from the other threads, as the loop applied it
// (docs/recording.md "Replay"): with the master samples the session
// recorded in posting order, this is everything a replay needs to run the
// same cycles again and get the same commands. Plain data, trivially
// copyable: it travels in the telemetry ring.

#include <array>
#include <cstdint>

namespace lapsurgie::teleop {

struct ArmCycleInputs {
  /// Master samples posted for this arm since the loop started, counted at
  /// this cycle's take: the cycle took the samples numbered (previous
  /// take's count, this count] — the newest SampleQueue::kCapacity of them
  /// when more were pending (the oldest are dropped, as the loop does).
  std::uint64_t master_posted = 0;
  std::int8_t engage = -1;  ///< -1 no request, 0 disengage, 1 engage
  bool measured = false;    ///< a measured state was taken
  double measured_t = 0.0;  ///< s, loop clock: when it arrived
  bool measured_has_pose = false;
  std::array<double, 3> measured_position{};                      ///< m, base_T_ee
  std::array<double, 4> measured_quaternion_xyzw{0.0, 0.0, 0.0, 1.0};
  bool link_lost = false;  ///< the transport reported the link lost
  double link_lost_t = 0.0;
  bool rcm_calibration = false;  ///< a new RCM calibration was applied (its content: the journal)
  bool second_writer = false;    ///< a second writer on a master topic was reported
  double second_writer_t = 0.0;
};

struct CycleInputs {
  /// False: a poster held the inputs and this cycle took nothing (the next one does).
  bool taken = false;
  std::array<ArmCycleInputs, 2> arms{};  ///< by index_of(arm)
  bool acknowledge = false;
  bool scale_requested = false;
  double scale = 0.0;  ///< the requested scale (the cycle may refuse it)
  std::int8_t absolute_orientation = -1;  ///< -1 no request, 0 relative, 1 absolute
  std::int8_t robot_state = -1;           ///< RobotOperatingState taken, as its integer; -1 none
  std::int8_t readiness = -1;             ///< bit 0 is_homed, bit 1 is_busy; -1 none
  bool base_T_cam = false;                ///< a new registration was applied
  std::array<double, 3> base_T_cam_position{};
  std::array<double, 4> base_T_cam_quaternion_xyzw{0.0, 0.0, 0.0, 1.0};
  bool internal_error = false;  ///< internal_error latched at this take
  double internal_error_t = 0.0;
  /// A presented endoscope frame noted this cycle (note_frame_presented), at this loop time.
  bool frame_presented = false;
  double frame_presented_t = 0.0;
};

}  // namespace lapsurgie::teleop
