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

#include <memory>

#include "lapsurgie/devices/dds/dds_settings.hpp"
#include "lapsurgie/devices/master_input.hpp"

namespace lapsurgie::devices::dds {

Expected<std::unique_ptr<MasterInput>> make_dvrk_master(const DdsSettings& settings);

}  // namespace lapsurgie::devices::dds
