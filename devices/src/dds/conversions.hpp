#pragma once
// Between the generated ROS 2 types and the plain C++ views of messages.hpp.
// Stamps: seconds = sec + nanosec·1e-9 (builtin_interfaces/Time).

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "builtin_interfaces/msg/Time.h"
#include "crtk_msgs/msg/OperatingState.h"
#include "geometry_msgs/msg/PoseStamped.h"
#include "lapsurgie/common/expected.hpp"
#include "lapsurgie/devices/dds/messages.hpp"
#include "lapsurgie_msgs/msg/ConsoleState.h"
#include "sensor_msgs/msg/JointState.h"

namespace lapsurgie::devices::dds {

double to_seconds(const builtin_interfaces::msg::Time& time);
/// Negative or non-finite seconds give 0; beyond 2038 saturates.
builtin_interfaces::msg::Time to_time(double seconds);
/// `stamp` when non-zero, else the wall clock now.
double stamp_or_now(double stamp);

/// Exact: ns since the epoch ↔ builtin_interfaces/Time.
builtin_interfaces::msg::Time to_time_ns(std::int64_t nanoseconds);
std::int64_t to_nanoseconds(const builtin_interfaces::msg::Time& time);

geometry_msgs::msg::PoseStamped to_pose_stamped(const Eigen::Isometry3d& a_T_b,
                                                const builtin_interfaces::msg::Time& stamp,
                                                const std::string& frame_id);
ReceivedPose to_received_pose(const geometry_msgs::msg::PoseStamped& msg);

sensor_msgs::msg::JointState to_joint_state(const builtin_interfaces::msg::Time& stamp,
                                            std::vector<std::string> names,
                                            std::vector<double> positions);

/// A dVRK console button event as its ROS bridge encodes it in Joy
/// buttons[0] (docs/dvrk.md): 0 released, 1 pressed, 2 quick tap (a press
/// too short to count as one: the level does not change).
enum class DvrkButton { released, pressed, quick_tap };
std::optional<DvrkButton> parse_dvrk_button(std::int32_t value);

/// "ENABLED" → enabled, "DISABLED"/"PAUSED" → disabled, "FAULT" → fault; else none.
std::optional<teleop::RobotOperatingState> parse_operating_state(std::string_view text);
std::optional<teleop::ArmState> parse_arm_state(std::string_view text);

lapsurgie_msgs::msg::ConsoleState to_console_state(const ConsoleStateView& view);
/// Arms are matched by their "arm" field ("left"/"right"); fails on an
/// unknown arm or state name.
Expected<ConsoleStateView> to_console_state_view(const lapsurgie_msgs::msg::ConsoleState& msg);

}  // namespace lapsurgie::devices::dds
