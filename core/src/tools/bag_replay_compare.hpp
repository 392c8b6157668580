#pragma once
// The comparison of a replayed cycle with the recorded one (docs/recording.md
// "Replay"): state, published, the commanded wrist and tip, the jaw.

#include <string>
#include <vector>

#include "lapsurgie/tools/bag_replay.hpp"

namespace lapsurgie::tools {

class Comparison {
 public:
  explicit Comparison(const BagReplayTolerances& tolerances) : tolerances_(tolerances) {}
  /// Compares both arms and adds to `report` (compared, divergences, maxima).
  void compare(const teleop::TelemetryRecord& recorded, const teleop::TelemetryRecord& replayed,
               BagReplayReport& report) const;

 private:
  BagReplayTolerances tolerances_;
};

/// The servo_cp check (BagReplayReport::servo_*): the replayed wrist
/// commands by their master stamp, against the recorded messages.
class ServoCheck {
 public:
  explicit ServoCheck(const BagReplayTolerances& tolerances) : tolerances_(tolerances) {}
  void add(const teleop::TelemetryRecord& replayed);
  /// Counts into `report` (after the cycles: it reads diverged()); when the
  /// replay agrees with the telemetry, a message that matches no command is
  /// warned about in `warnings`.
  void check(const std::vector<RecordedServo>& servo, BagReplayReport& report,
             std::vector<std::string>& warnings) const;

 private:
  struct Command {
    std::int64_t stamp_ns;
    std::array<double, 3> position;
    std::array<double, 4> quaternion_xyzw;
  };
  BagReplayTolerances tolerances_;
  std::array<std::vector<Command>, 2> commands_;  ///< per arm, in cycle order
};

/// rad between two x, y, z, w quaternions (accurate near 0, unlike acos).
double quaternion_distance(const std::array<double, 4>& a_xyzw, const std::array<double, 4>& b_xyzw);

}  // namespace lapsurgie::tools
