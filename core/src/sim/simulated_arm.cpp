#include "lapsurgie/sim/simulated_arm.hpp"

#include <algorithm>
#include <cmath>

#include "arm_event.hpp"

#include "lapsurgie/kinematics/inverse_map.hpp"

namespace lapsurgie::sim {
namespace {

teleop::Event make_event(double t, teleop::Arm arm, const char* name, std::string message) {
  return detail::arm_event(t, arm, name, std::move(message));
}

}  // namespace

Expected<SimulatedArm> SimulatedArm::create(teleop::Arm arm,
                                            const kinematics::InstrumentProfile& profile,
                                            const Eigen::Vector3d& base_p_rcm,
                                            const Eigen::Isometry3d& base_T_tt_start,
                                            const ArmOptions& options, double t) {
  const std::string name(teleop::to_string(arm));
  if (auto violation = find_follower_violation(options.follower)) {
    return Error{name + " arm: " + *violation};
  }
  if (!(std::isfinite(options.jaw_speed) && options.jaw_speed > 0.0)) {
    return Error{name + " arm: jaw_speed: must be a finite number > 0 rad/s"};
  }
  if (options.base_frame.empty()) return Error{name + " arm: base_frame: must name the robot's base frame"};
  if (auto violation = kinematics::find_profile_violation(profile)) {
    return Error{name + " arm: bad instrument profile: " + *violation};
  }
  if (!base_p_rcm.allFinite()) return Error{name + " arm: port is not finite"};
  const kinematics::InverseResult start =
      kinematics::InverseMap(profile).solve(base_T_tt_start, base_p_rcm);
  if (start.status != kinematics::Status::ok) {
    return Error{name + " arm: the start tip pose is not reachable through the port with status "
                        "ok (got " + std::string(kinematics::to_string(start.status)) +
                 (start.error.empty() ? std::string() : ": " + start.error) + ")"};
  }
  SimulatedInstrument instrument(profile, base_p_rcm);
  auto pose = instrument.at(*start.base_T_ee);
  if (!pose) return Error{name + " arm: start pose: " + pose.error().message};
  return SimulatedArm(arm, std::move(instrument), pose.value(), options, t);
}

SimulatedArm::SimulatedArm(teleop::Arm arm, SimulatedInstrument instrument,
                           const InstrumentPose& start, const ArmOptions& options, double t)
    : arm_(arm),
      instrument_(std::move(instrument)),
      follower_(arm, start.base_T_ee, options.follower, t),
      jaw_(instrument_.profile().jaw_max, options.jaw_speed),
      base_frame_(options.base_frame) {
  output_.t = t;
  output_.instrument = start;
  output_.jaw = jaw_.value();
  record(start);
}

void SimulatedArm::count_servo(const ServoCpCommand& command) {
  ++statistics_.commands_received;
  if (command.stamp > statistics_.last_stamp && command.received_wall > 0.0) {
    statistics_.last_stamp = command.stamp;
    const double latency = command.received_wall - command.stamp;
    // Clocks of two machines may disagree; the histogram would hide it as 0.
    if (latency < 0.0) ++statistics_.stale_stamps;
    statistics_.servo_latency.add(latency);
  }
}

void SimulatedArm::report_refusal(double t, const std::string& what, const std::string& why,
                                  std::vector<teleop::Event>& events) {
  const std::string message =
      what + " refused: " + std::string(teleop::to_string(arm_)) + " arm: " + why;
  if (statistics_.note_refusal(message)) {
    events.push_back(make_event(t, arm_, arm_events::command_refused, message));
  }
}

std::optional<std::string> SimulatedArm::command(const ServoCpCommand& command,
                                                 std::vector<teleop::Event>& events) {
  count_servo(command);
  auto target = validate_servo_cp(command, base_frame_);
  if (!target) {
    ++statistics_.commands_refused;
    report_refusal(command.t, "servo_cp", target.error().message, events);
    return target.error().message;
  }
  const double offset =
      (target.value().translation() - output_.instrument.base_T_ee.translation()).norm();
  if (follower_.holding()) {
    statistics_.max_resume_offset = std::max(statistics_.max_resume_offset, offset);
    if (statistics_.first_resumes.size() < ArmStatistics::kKeptResumes) {
      statistics_.first_resumes.push_back({command.t, offset});
    }
  }
  statistics_.max_command_offset = std::max(statistics_.max_command_offset, offset);
  follower_.set_target(target.value(), command.t, events);
  return std::nullopt;
}

void SimulatedArm::refuse(const ServoCpCommand& command, const std::string& why,
                          std::vector<teleop::Event>& events) {
  count_servo(command);
  ++statistics_.commands_refused;
  report_refusal(command.t, "servo_cp", why, events);
}

std::optional<std::string> SimulatedArm::command_jaw(const JawCommand& command,
                                                     std::vector<teleop::Event>& events) {
  ++statistics_.jaw_received;
  if (auto problem = jaw_problem(command.jaw, jaw_.jaw_max())) {
    ++statistics_.jaw_refused;
    report_refusal(command.t, "jaw/servo_jp", *problem, events);
    return problem;
  }
  jaw_.set_target(command.jaw);
  return std::nullopt;
}

void SimulatedArm::refuse_jaw(const JawCommand& command, const std::string& why,
                              std::vector<teleop::Event>& events) {
  ++statistics_.jaw_received;
  ++statistics_.jaw_refused;
  report_refusal(command.t, "jaw/servo_jp", why, events);
}

void SimulatedArm::hold(double t) {
  follower_.hold(t);
  jaw_.set_target(jaw_.value());
}

void SimulatedArm::step(double t, std::vector<teleop::Event>& events) {
  if (!(t - output_.t > 0.0)) return;
  move_wrist(follower_.propose(t, events), t, events);
}

bool SimulatedArm::drive(const Eigen::Isometry3d& base_T_ee, double t, std::vector<teleop::Event>& events) {
  if (!(t - output_.t > 0.0)) return true;
  return move_wrist(base_T_ee, t, events);
}

bool SimulatedArm::move_wrist(const Eigen::Isometry3d& proposal, double t, std::vector<teleop::Event>& events) {
  const double dt = t - output_.t;
  const std::string name(teleop::to_string(arm_));
  auto pose = instrument_.at(proposal);
  if (pose) {
    follower_.settle(proposal, t);
    output_.instrument = pose.value();
    if (output_.blocked) {
      output_.blocked = false;
      events.push_back(make_event(t, arm_, arm_events::pose_possible, name + " arm moving again"));
    }
  } else {
    // Physically the passive chain would bind: the wrist stays where it was.
    follower_.settle(follower_.pose(), t);
    ++statistics_.blocked_steps;
    if (!output_.blocked) {
      output_.blocked = true;
      ++statistics_.blocked_episodes;
      events.push_back(make_event(
          t, arm_, arm_events::pose_impossible,
          name + " arm stopped: the next wrist pose is impossible for the instrument through "
                 "its port (" + pose.error().message + ")"));
    }
  }
  output_.t = t;
  output_.jaw = jaw_.step(dt);
  output_.holding = follower_.holding();
  statistics_.hold_episodes = follower_.hold_episodes();
  record(output_.instrument);
  if (!follower_.holding() && follower_.last_command()) {
    const Eigen::Isometry3d& command = *follower_.last_command();
    const Eigen::Isometry3d& wrist = output_.instrument.base_T_ee;
    statistics_.tracking_position.add((wrist.translation() - command.translation()).norm());
    statistics_.tracking_rotation.add(math::rotation_distance(wrist.linear(), command.linear()));
  }
  return pose.has_value();
}

void SimulatedArm::record(const InstrumentPose& pose) {
  statistics_.theta1.add(pose.theta1);
  statistics_.theta2.add(pose.theta2);
  statistics_.insertion.add(pose.insertion);
  if (!pose.within_limits) ++statistics_.beyond_limit_steps;
}

}  // namespace lapsurgie::sim
