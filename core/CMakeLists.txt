# core: the Qt-free heart of the console. Eigen, Ceres, OpenCV (core, calib3d,
# aruco) and nlohmann_json only; never Qt, Fast DDS or GStreamer.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core calib3d aruco)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)

add_library(lapsurgie_core STATIC
  src/common/build_info.cpp
  src/math/validation.cpp
  src/io/pose_json.cpp
  src/io/text_file.cpp
  src/io/json_document.cpp
  src/kinematics/instrument_profile.cpp
  src/kinematics/forward_map.cpp
  src/kinematics/closed_form.cpp
  src/kinematics/soft_limit_solver.cpp
  src/kinematics/soft_limit_search.cpp
  src/kinematics/inverse_map.cpp
  src/tools/kin_protocol.cpp
  src/teleop/types.cpp
  src/teleop/config_file.cpp
  src/teleop/master_mapping.cpp
  src/teleop/grasper.cpp
  src/teleop/speed_limiter.cpp
  src/teleop/supervisor.cpp
  src/teleop/supervisor_validation.cpp
  src/teleop/supervisor_checks.cpp
  src/teleop/supervisor_reports.cpp
  src/teleop/loop_clock.cpp
  src/teleop/fixed_rate_loop.cpp
  src/teleop/teleop_cycle.cpp
  src/teleop/teleop_loop_thread.cpp
  src/teleop/master_script.cpp
  src/teleop/demo_script.cpp
  src/teleop/demo_protocol.cpp
  src/teleop/realtime.cpp
  src/teleop/phase_aligner.cpp
  src/tools/replay_session.cpp
  src/calibration/calibration_config.cpp
  src/io/json_rules.cpp
  src/sim/trainer_box.cpp
  src/sim/commands.cpp
  src/sim/arm_follower.cpp
  src/sim/jaw_servo.cpp
  src/sim/simulated_instrument.cpp
  src/sim/arm_statistics.cpp
  src/sim/simulated_arm.cpp
  src/sim/scene_snapshot.cpp
  src/sim/patient_simulator.cpp
  ${LAPSURGIE_SHIPPED_PROFILES_SOURCE}
  ${LAPSURGIE_SHIPPED_TRAINER_BOX_SOURCE}
  ${LAPSURGIE_SHIPPED_CONFIG_SOURCE}
)
add_library(lapsurgie::core ALIAS lapsurgie_core)
# Each area lists its own files (one owner per fragment).
include(video.cmake)
include(sim_render.cmake)
include(calibration.cmake)
include(calibration_files.cmake)
include(robot.cmake)
include(robot_bridge.cmake)
include(safe_io.cmake)
include(study.cmake)
include(sim_task.cmake)
include(recording.cmake)
include(bag_replay.cmake)
target_include_directories(lapsurgie_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(lapsurgie_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lapsurgie_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Ceres::ceres
  PRIVATE opencv_core opencv_calib3d opencv_aruco Threads::Threads)
target_compile_definitions(lapsurgie_core PRIVATE
  LAPSURGIE_PROJECT_VERSION="${PROJECT_VERSION}")
lapsurgie_strict_warnings(lapsurgie_core)
