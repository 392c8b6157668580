#pragma once
// The dVRK masters over DDS, as dVRK's ROS 2 dvrk_system publishes them
// (docs/dvrk.md): /MTML/measured_cp, /MTMR/measured_cp (PoseStamped),
// /MTML|MTMR/gripper/measured_js (JointState position[0]), and the console's
// /console/clutch, /operator_present, /camera (Joy buttons[0]: 0 released,
// 1 pressed, 2 quick tap) and /console/teleop/enable (Bool), under the
// configured console namespace. Readers BEST_EFFORT KEEP_LAST 1 VOLATILE
// with no deadline requested (dVRK's publishers offer none, and a requested
// deadline would refuse the match); freshness is the supervisor's staleness
// check. Poses go on unvalidated (the supervisor rejects non-unit or
// non-finite ones and faults).
//
// Delivery: sink.sample for every pose (t left 0, stamp = header stamp,
// receive_wall_ns = system clock at receipt, the last gripper reading of
// that arm with gripper_t = the sink's clock (sink.now) at its receipt;
// gripper_valid false before the first reading and after its writer left).
// sink.pedals with the whole pedal state on every change of one pedal; a
// quick tap changes nothing; a pedal whose writer is gone (unmatched: at
// once when dVRK closes it, after its participant's lease when it crashed)
// is released, and operator_present with it. A pedal pressed
// before the master started reads released until its next event.
// sink.teleop_enable with each valid teleop/enable request. Malformed
// messages are refused, counted (rejected()) and reported to `on_rejected`.
// Sink calls run on Fast DDS threads, possibly two at once for different
// topics (pedal calls are serialised); none runs after stop() or the
// destructor returned; an exception from one is caught and reported
// (lapsurgie/devices/internal_error.hpp). The participant is joined at
// creation, the readers exist between start() and stop(); start() on a
// started master is refused.

#include <functional>
#include <memory>
#include <string>

#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/devices/master_input.hpp"

namespace lapsurgie::devices::dds {

/// `on_rejected` (optional, DDS thread): a message that carries nothing
/// usable (JointState without a finite position, Joy without a dVRK button
/// value, a Bool byte other than 0 or 1): topic and why.
Expected<std::unique_ptr<MasterInput>> make_dvrk_master(
    const DdsSettings& settings,
    std::function<void(const std::string& topic, const std::string& problem)> on_rejected = {});

}  // namespace lapsurgie::devices::dds
