#pragma once
// What the DDS threads leave for the bridge's loop: every rt/lowstate sample
// (the controller checks and counts each one), every servo_cp and operator
// request, with their receive times, and the console link's rejections (app/common/bounded_queue.hpp).

#include <string>

#include "../common/bounded_queue.hpp"
#include "lapsurgie/robot/g1_bridge_controller.hpp"
#include "lapsurgie/robot/g1_low_level.hpp"

namespace lapsurgie::app {

struct ReceivedLowState {
  robot::g1::LowState state;
  double t = 0.0;  ///< loop clock at reception
};

struct ReceivedServo {
  teleop::Arm arm = teleop::Arm::left;
  robot::ServoTarget target;  ///< target.t: loop clock at reception
  double stamp = 0.0;         ///< header stamp, s since the epoch (the master sample it realises)
};

/// 64 per kind: 128 ms at 500 Hz.
struct BridgeMailbox {
  BoundedQueue<ReceivedLowState, 64> lowstate;
  BoundedQueue<ReceivedServo, 64> servo;
  BoundedQueue<std::string, 16> requests;
  /// The console link's rejections ("<topic>: <problem>", e.g. a second
  /// servo_cp writer refused), for the event lines and the report.
  BoundedQueue<std::string, 16> rejected;

  [[nodiscard]] std::uint64_t dropped() const {
    return lowstate.dropped() + servo.dropped() + requests.dropped() + rejected.dropped();
  }
};

}  // namespace lapsurgie::app
