# tests/devices: the DDS link over real Fast DDS on loopback, in one process,
# and the scripted master in real time.
# One GoogleTest binary; each test is its own CTest test (label integration)
# on its own DDS domain (150 + n), so CTest may run them in parallel.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(lapsurgie_devices_tests
  dds_settings_test.cpp
  robot_link_test.cpp
  robot_link_validation_test.cpp
  single_writer_test.cpp
  dvrk_master_test.cpp
  dvrk_master_safety_test.cpp
  fake_dvrk.hpp
  internal_error_test.cpp
  dds_participant_test.cpp
  scripted_master_test.cpp
  interactive_master_test.cpp
  security_link_test.cpp
)
include(video.cmake)
include(g1.cmake)
include(peer_text.cmake)
include(command_publisher.cmake)
include(security.cmake)
include(task_events.cmake)
include(recording.cmake)
include(video_recording.cmake)
include(session.cmake)
# lapsurgie_dds_types and Fast DDS directly: the tests play the other side
# (dVRK, a robot bridge, ros2 topic echo) with plain generated types.
target_link_libraries(lapsurgie_devices_tests PRIVATE
  lapsurgie::devices lapsurgie_dds_types fastrtps fastcdr GTest::gtest_main)
lapsurgie_strict_warnings(lapsurgie_devices_tests)
# GoogleTest's EXPECT_* macros expand to if/else: "if (c) EXPECT_..." is idiomatic.
target_compile_options(lapsurgie_devices_tests PRIVATE -Wno-dangling-else)
gtest_discover_tests(lapsurgie_devices_tests TEST_PREFIX "integration.devices."
                     PROPERTIES LABELS integration TIMEOUT 60
                     DISCOVERY_TIMEOUT 60)
