# devices: everything that touches the outside world, behind plain C++
# interfaces. Fast DDS and GStreamer stay private to this target.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSTREAMER REQUIRED IMPORTED_TARGET gstreamer-1.0>=1.22 gstreamer-app-1.0>=1.22)
# fastddsgen generates the ROS 2 message types of devices/idl at build time.
find_program(LAPSURGIE_FASTDDSGEN fastddsgen REQUIRED)
add_subdirectory(idl)

add_library(lapsurgie_devices STATIC
  src/runtime_info.cpp
  src/common/internal_error.cpp
  # DDS link (interfaces.md)
  src/dds/dds_settings.cpp
  src/dds/messages.cpp
  src/dds/participant.cpp
  src/dds/security_qos.cpp
  src/dds/endpoints.cpp
  src/dds/qos.cpp
  src/dds/conversions.cpp
  src/dds/bridge_conversions.cpp
  src/dds/robot_link.cpp
  src/dds/patient_side_link.cpp
  src/dds/dvrk_master.cpp
  src/dds/raw_bool_type.cpp
  # the Unitree G1's own topics (docs/g1.md)
  src/dds/g1_conversions.cpp
  src/dds/g1_link.cpp
  # scripted master and the teleoperation session
  src/master/scripted_master.cpp
  src/master/interactive_master.cpp
  src/session/command_publisher.cpp
  src/session/teleop_session.cpp
  src/session/session_report.cpp
)
add_library(lapsurgie::devices ALIAS lapsurgie_devices)
include(video.cmake)
include(task_events.cmake)
include(recording.cmake)
target_include_directories(lapsurgie_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(lapsurgie_devices
  PUBLIC lapsurgie::core
  PRIVATE lapsurgie_dds_types fastrtps fastcdr PkgConfig::GSTREAMER)
lapsurgie_strict_warnings(lapsurgie_devices)
include(src/security/security.cmake)
