#include "bag_input.hpp"

#include <string>

namespace lapsurgie::app {

Expected<tools::BagReplayInput> bag_replay_input(const devices::recording::Recording& recording,
                                                 const std::optional<teleop::TeleopConfig>& config_override) {
  auto setup = tools::setup_from_journal(recording.journal, config_override);
  if (!setup) return Error{recording.directory.string() + ": " + setup.error().message};
  if (recording.cycles.empty()) {
    return Error{recording.directory.string() + ": no loop cycles (/lapsurgie/console/telemetry) to replay"};
  }
  tools::BagReplayInput input;
  input.config = std::move(setup->config);
  input.rcm_before_start = setup->rcm_before_start;
  input.base_T_cam_before_start = setup->base_T_cam_before_start;
  input.video_hold_after = setup->video_hold_after;
  input.rcm_changes = std::move(setup->rcm_changes);
  input.warnings = std::move(setup->warnings);
  if (recording.undecodable > 0) {
    input.warnings.push_back(std::to_string(recording.undecodable) + " message(s) of the bag did not decode");
  }
  input.cycles.reserve(recording.cycles.size());
  for (const auto& cycle : recording.cycles) input.cycles.push_back(cycle.record);
  std::uint64_t duplicates = 0;
  for (const auto& master : recording.master_inputs) {
    if (master.index == 0) continue;  // numbered from 1: a 0 was never posted
    if (!input.master[teleop::index_of(master.arm)].put(master.index, master.sample)) ++duplicates;
  }
  input.servo.reserve(recording.commands.size());
  for (const auto& command : recording.commands) {
    tools::RecordedServo servo;
    servo.arm = command.arm;
    servo.stamp_ns = command.stamp_ns;
    servo.position = {command.position.x(), command.position.y(), command.position.z()};
    servo.quaternion_xyzw = {command.quaternion_xyzw[0], command.quaternion_xyzw[1], command.quaternion_xyzw[2],
                             command.quaternion_xyzw[3]};
    input.servo.push_back(servo);
  }
  if (duplicates > 0) {
    input.warnings.push_back(std::to_string(duplicates) + " master sample number(s) recorded twice: the last kept");
  }
  return input;
}

}  // namespace lapsurgie::app
