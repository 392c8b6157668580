#pragma once
// The dVRK masters over DDS, as dVRK's ROS 2 dvrk_system publishes them
// (interfaces.md "Master side"): /MTML/measured_cp, /MTMR/measured_cp
// (PoseStamped), /MTML|MTMR/gripper/measured_js (JointState position[0]),
// /console/clutch, /operator_present, /camera (Joy buttons[0]). Readers
// BEST_EFFORT KEEP_LAST 1 with no deadline requested (dVRK's publishers offer
// none, and a requested deadline would refuse the match); freshness is the
// supervisor's staleness check. Poses go on unvalidated (the supervisor
// rejects non-unit or non-finite ones and faults); a pose before any gripper
// sample carries gripper 0.
//
// Delivery: sink.sample for every pose (t left 0, stamp = header stamp, the
// last gripper angle of that arm); sink.pedals with the whole pedal state on
// every change of one pedal (buttons[0] != 0: pressed). Sink calls run on
// Fast DDS threads, possibly two at once for different topics (pedal calls
// are serialised); none runs after stop() or the destructor returned.
// The participant is joined at creation, the readers exist between start()
// and stop(); start() on a started master is refused.

#include <functional>
#include <memory>
#include <string>

#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/devices/master_input.hpp"

namespace lapsurgie::devices::dds {

/// `on_rejected` (optional, DDS thread): a message that carries nothing
/// usable (JointState without position, Joy without buttons): topic and why.
Expected<std::unique_ptr<MasterInput>> make_dvrk_master(
    const DdsSettings& settings,
    std::function<void(const std::string& topic, const std::string& problem)> on_rejected = {});

}  // namespace lapsurgie::devices::dds
