# lapsurgie_msgs as a ROS 2 interface package, for a colcon workspace on the
# ROS 2 side (ros2 topic echo /lapsurgie/console/state, ros2 bag). Not part of
# the console's own build: the console generates its types from
# devices/idl/lapsurgie_msgs, and tests/integration/ros2_msgs_check.py checks
# that these .msg files and that IDL agree field by field.
cmake_minimum_required(VERSION 3.16)
project(lapsurgie_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ArmStatus.msg"
  "msg/ConsoleState.msg"
  "msg/BridgeArmState.msg"
  "msg/BridgeRequest.msg"
  "msg/BridgeState.msg"
  "msg/TaskEvent.msg"
  "msg/ArmLoopTelemetry.msg"
  "msg/LoopTelemetry.msg"
  "msg/MasterInput.msg"
  "msg/JournalEntry.msg"
  "msg/VideoFrame.msg"
  DEPENDENCIES std_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
