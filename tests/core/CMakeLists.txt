# One GoogleTest binary for core; each test is its own CTest test (label unit).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(lapsurgie_core_tests
  chain_fixtures.cpp
  instrument_profile_test.cpp
  forward_map_test.cpp
  inverse_map_test.cpp
  inverse_map_limits_test.cpp
  kin_protocol_test.cpp
  teleop_config_test.cpp
  teleop_mapping_test.cpp
  teleop_grasper_speed_test.cpp
  teleop_supervisor_test.cpp
  teleop_supervisor_property_test.cpp
  teleop_safety_test.cpp
  teleop_loop_safety_test.cpp
  teleop_loop_test.cpp
  teleop_replay_test.cpp
  teleop_cycle_test.cpp
  teleop_cycle_allocation_test.cpp
  teleop_calibration_test.cpp
  calibration_config_test.cpp
  teleop_measured_state_test.cpp
  teleop_demo_script_test.cpp
  teleop_demo_protocol_test.cpp
  sim_trainer_box_test.cpp
  sim_arm_follower_test.cpp
  sim_instrument_test.cpp
  sim_patient_simulator_test.cpp
)
include(video.cmake)
include(sim_render.cmake)
include(calibration.cmake)
include(calibration_files.cmake)
include(robot.cmake)
include(robot_bridge.cmake)
include(kinematics.cmake)
include(safe_io.cmake)
include(study.cmake)
include(sim_task.cmake)
include(recording.cmake)
include(bag_replay.cmake)
include(common.cmake)
target_link_libraries(lapsurgie_core_tests PRIVATE lapsurgie::core GTest::gtest_main)
configure_file(core_test_paths.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core_test_paths.hpp @ONLY)
target_include_directories(lapsurgie_core_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
lapsurgie_strict_warnings(lapsurgie_core_tests)
# GoogleTest's EXPECT_* macros expand to if/else: "if (c) EXPECT_..." is idiomatic.
target_compile_options(lapsurgie_core_tests PRIVATE -Wno-dangling-else)
gtest_discover_tests(lapsurgie_core_tests TEST_PREFIX "unit." PROPERTIES LABELS unit
                     DISCOVERY_TIMEOUT 60)
