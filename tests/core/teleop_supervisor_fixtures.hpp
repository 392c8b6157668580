#pragma once
// Shared by the supervisor tests (teleop_supervisor_test.cpp and
// teleop_supervisor_property_test.cpp): the loop period, poses, inverse
// results of each kind, event look-ups, and the scripted console (Bench).

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "lapsurgie/kinematics/inverse_map.hpp"
#include "lapsurgie/teleop/supervisor.hpp"
#include "lapsurgie/teleop/types.hpp"

namespace lapsurgie::test {

inline constexpr double kDt = 0.002;  // 500 Hz
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline Eigen::Isometry3d pose_at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = p;
  return pose;
}

inline kinematics::InverseResult solved(kinematics::Status status,
                                        const Eigen::Isometry3d& base_T_ee) {
  kinematics::InverseResult result;
  result.status = status;
  result.base_T_ee = base_T_ee;
  result.base_T_h1 = base_T_ee;
  result.theta1 = 0.1;
  result.theta2 = 0.2;
  if (status == kinematics::Status::limited) result.error = "theta1 at its limit";
  return result;
}

inline kinematics::InverseResult failed(kinematics::Status status) {
  kinematics::InverseResult result;
  result.status = status;
  result.error =
      status == kinematics::Status::unreachable ? "tip outside the port" : "non-unit quaternion";
  return result;
}

inline bool has_event(const std::vector<teleop::Event>& events, std::string_view name,
                      std::optional<teleop::Arm> arm) {
  return std::any_of(events.begin(), events.end(), [&](const teleop::Event& e) {
    return e.name == name && e.arm == arm;
  });
}
inline long count_events(const std::vector<teleop::Event>& events, std::string_view name) {
  return std::count_if(events.begin(), events.end(),
                       [&](const teleop::Event& e) { return e.name == name; });
}

inline const Eigen::Isometry3d kGood = pose_at(Eigen::Vector3d(0.0, 0.0, 0.1));
inline const Eigen::Isometry3d kOther = pose_at(Eigen::Vector3d(0.001, 0.0, 0.1));  // within one step

/// A console with both arms connected, calibrated, the robot ENABLED, the
/// operator present and both masters streaming at 500 Hz.
struct Bench {
  teleop::Supervisor sup;
  double t = 0.0;
  teleop::Pedals pedals{false, true, false};
  std::array<Eigen::Vector3d, 2> master{Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(-0.1, 0, 0)};
  std::array<bool, 2> link_up{true, true};
  std::array<bool, 2> streaming{true, true};
  /// The robot's measured wrist: a perfect robot, where it was last sent.
  std::array<Eigen::Isometry3d, 2> measured{kGood, kGood};
  std::vector<teleop::Event> events;

  Bench() {
    sup.set_robot_operating_state(teleop::RobotOperatingState::enabled);
    for (teleop::Arm arm : teleop::kArms) sup.set_calibration_valid(arm, true);
    step();
  }
  void collect() {
    for (teleop::Event& e : sup.drain_events()) events.push_back(std::move(e));
  }
  std::vector<teleop::Event> take() { return std::exchange(events, {}); }
  teleop::MasterSample sample(teleop::Arm arm) const {
    return teleop::MasterSample{t, pose_at(master[index_of(arm)]), 0.3};
  }
  teleop::SampleCheck send(teleop::Arm arm, const teleop::MasterSample& s) {
    teleop::SampleCheck check = sup.check_master_sample(arm, s, t);
    collect();
    return check;
  }
  teleop::CycleEdges step() {
    t += kDt;
    sup.set_pedals(pedals);
    for (teleop::Arm arm : teleop::kArms) {
      if (link_up[index_of(arm)]) sup.note_measured_state(arm, t, measured[index_of(arm)]);
      if (streaming[index_of(arm)]) send(arm, sample(arm));
    }
    teleop::CycleEdges edges = sup.update(t);
    collect();
    return edges;
  }
  teleop::PublishDecision decide(teleop::Arm arm, const kinematics::InverseResult& result,
                                 bool clamped = false) {
    teleop::PublishDecision d = sup.decide(arm, result, clamped, t);
    if (d.publish) measured[index_of(arm)] = d.base_T_ee;
    collect();
    return d;
  }
  teleop::CycleEdges engage(teleop::Arm arm) {
    sup.request_engage(arm, true);
    return step();
  }
};


}  // namespace lapsurgie::test
