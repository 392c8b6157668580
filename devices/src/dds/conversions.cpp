#include "conversions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "lapsurgie/common/sanitize_text.hpp"

namespace lapsurgie::devices::dds {

double to_seconds(const builtin_interfaces::msg::Time& time) {
  return static_cast<double>(time.sec()) + static_cast<double>(time.nanosec()) * 1e-9;
}

builtin_interfaces::msg::Time to_time(double seconds) {
  builtin_interfaces::msg::Time time;
  if (!std::isfinite(seconds) || seconds <= 0.0) return time;
  constexpr double max_sec = std::numeric_limits<std::int32_t>::max();
  if (seconds >= max_sec) {
    time.sec(std::numeric_limits<std::int32_t>::max());
    return time;
  }
  double whole = std::floor(seconds);
  auto nanosec = std::llround((seconds - whole) * 1e9);
  if (nanosec >= 1'000'000'000) {  // rounding carried into the next second
    nanosec -= 1'000'000'000;
    whole += 1.0;
  }
  time.sec(static_cast<std::int32_t>(whole));
  time.nanosec(static_cast<std::uint32_t>(nanosec));
  return time;
}

builtin_interfaces::msg::Time to_time_ns(std::int64_t nanoseconds) {
  builtin_interfaces::msg::Time time;
  if (nanoseconds <= 0) return time;
  constexpr std::int64_t kPerSecond = 1'000'000'000;
  const std::int64_t seconds = std::min<std::int64_t>(nanoseconds / kPerSecond,
                                                      std::numeric_limits<std::int32_t>::max());
  time.sec(static_cast<std::int32_t>(seconds));
  time.nanosec(static_cast<std::uint32_t>(nanoseconds % kPerSecond));
  return time;
}

std::int64_t to_nanoseconds(const builtin_interfaces::msg::Time& time) {
  return static_cast<std::int64_t>(time.sec()) * 1'000'000'000 + static_cast<std::int64_t>(time.nanosec());
}

double stamp_or_now(double stamp) { return stamp != 0.0 ? stamp : wall_clock_now(); }

geometry_msgs::msg::PoseStamped to_pose_stamped(const Eigen::Isometry3d& a_T_b,
                                                const builtin_interfaces::msg::Time& stamp,
                                                const std::string& frame_id) {
  geometry_msgs::msg::PoseStamped msg;
  msg.header().stamp(stamp);
  msg.header().frame_id(frame_id);
  const Eigen::Vector3d& a_p = a_T_b.translation();
  msg.pose().position().x(a_p.x());
  msg.pose().position().y(a_p.y());
  msg.pose().position().z(a_p.z());
  // The poses we publish are validated (orthonormal): linear() is the rotation.
  const Eigen::Quaterniond q(a_T_b.linear());
  msg.pose().orientation().x(q.x());
  msg.pose().orientation().y(q.y());
  msg.pose().orientation().z(q.z());
  msg.pose().orientation().w(q.w());
  return msg;
}

ReceivedPose to_received_pose(const geometry_msgs::msg::PoseStamped& msg) {
  ReceivedPose pose;
  pose.stamp_ns = to_nanoseconds(msg.header().stamp());
  pose.frame_id = sanitize_peer_text(msg.header().frame_id());
  const auto& p = msg.pose().position();
  pose.position = {p.x(), p.y(), p.z()};
  const auto& q = msg.pose().orientation();
  pose.quaternion_xyzw = {q.x(), q.y(), q.z(), q.w()};
  return pose;
}

sensor_msgs::msg::JointState to_joint_state(const builtin_interfaces::msg::Time& stamp, std::vector<std::string> names,
                                            std::vector<double> positions) {
  sensor_msgs::msg::JointState msg;
  msg.header().stamp(stamp);
  msg.name(std::move(names));
  msg.position(std::move(positions));
  return msg;
}

std::optional<DvrkButton> parse_dvrk_button(std::int32_t value) {
  switch (value) {
    case 0: return DvrkButton::released;
    case 1: return DvrkButton::pressed;
    case 2: return DvrkButton::quick_tap;
    default: return std::nullopt;
  }
}

std::optional<teleop::RobotOperatingState> parse_operating_state(std::string_view text) {
  using teleop::RobotOperatingState;
  if (text == "ENABLED") return RobotOperatingState::enabled;
  // PAUSED: the robot holds and takes no commands, for the console as DISABLED.
  if (text == "DISABLED" || text == "PAUSED") return RobotOperatingState::disabled;
  if (text == "FAULT") return RobotOperatingState::fault;
  return std::nullopt;
}

std::optional<teleop::ArmState> parse_arm_state(std::string_view text) {
  using teleop::ArmState;
  for (const ArmState state : {ArmState::disabled, ArmState::ready, ArmState::engaged,
                               ArmState::clutched, ArmState::fault}) {
    if (text == teleop::to_string(state)) return state;
  }
  return std::nullopt;
}

lapsurgie_msgs::msg::ConsoleState to_console_state(const ConsoleStateView& view) {
  lapsurgie_msgs::msg::ConsoleState msg;
  msg.header().stamp(to_time(stamp_or_now(view.stamp)));
  for (const teleop::Arm arm : teleop::kArms) {
    const ArmStatusView& a = view.arms[teleop::index_of(arm)];
    lapsurgie_msgs::msg::ArmStatus status;
    status.arm(std::string(teleop::to_string(arm)));
    status.state(std::string(teleop::to_string(a.state)));
    status.engaged(a.state == teleop::ArmState::engaged);
    status.clutched(a.state == teleop::ArmState::clutched);
    status.fault(a.state == teleop::ArmState::fault);
    status.theta1(a.theta1);
    status.theta2(a.theta2);
    status.insertion(a.insertion);
    status.ik_status(a.ik_status);
    msg.arms().push_back(std::move(status));
  }
  msg.operator_present(view.operator_present);
  msg.clutch(view.clutch);
  msg.robot_state(view.robot_state);
  msg.status_text(view.status_text);
  return msg;
}

Expected<ConsoleStateView> to_console_state_view(const lapsurgie_msgs::msg::ConsoleState& msg) {
  ConsoleStateView view;
  view.stamp = to_seconds(msg.header().stamp());
  for (const auto& status : msg.arms()) {
    const auto arm = teleop::arm_from_string(status.arm());
    if (!arm) return Error{"unknown arm \"" + sanitize_peer_text(status.arm()) + "\""};
    const auto state = parse_arm_state(status.state());
    if (!state) return Error{"unknown arm state \"" + sanitize_peer_text(status.state()) + "\""};
    ArmStatusView& a = view.arms[teleop::index_of(*arm)];
    a.state = *state;
    a.theta1 = status.theta1();
    a.theta2 = status.theta2();
    a.insertion = status.insertion();
    a.ik_status = status.ik_status();
  }
  view.operator_present = msg.operator_present();
  view.clutch = msg.clutch();
  view.robot_state = sanitize_peer_text(msg.robot_state());
  view.status_text = sanitize_peer_text(msg.status_text());
  return view;
}

}  // namespace lapsurgie::devices::dds
