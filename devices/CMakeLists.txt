# devices: everything that touches the outside world, behind plain C++
# interfaces. Fast DDS and GStreamer stay private to this target.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSTREAMER REQUIRED IMPORTED_TARGET gstreamer-1.0>=1.22 gstreamer-app-1.0>=1.22)
# fastddsgen generates the ROS 2 message types of devices/idl at build time.
find_program(LAPSURGIE_FASTDDSGEN fastddsgen REQUIRED)

add_library(lapsurgie_devices STATIC
  src/runtime_info.cpp
)
add_library(lapsurgie::devices ALIAS lapsurgie_devices)
target_include_directories(lapsurgie_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(lapsurgie_devices
  PUBLIC lapsurgie::core
  PRIVATE fastrtps fastcdr PkgConfig::GSTREAMER)
lapsurgie_strict_warnings(lapsurgie_devices)
