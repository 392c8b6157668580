# lapsurgie-kin against an independent NumPy implementation of kinematics.md
# and, where limits bind, against the paper's SciPy solver (bench/reference).
find_program(LAPSURGIE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME integration.kin_cli_vs_reference
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kin_cli_check.py
                 --kin $<TARGET_FILE:lapsurgie-kin> --profile ${LAPSURGIE_DEFAULT_PROFILE}
                 --check-optimum)
set_tests_properties(integration.kin_cli_vs_reference PROPERTIES LABELS integration TIMEOUT 300)
# lapsurgie-kin g1 against the independent NumPy G1 kinematics (bench/reference).
add_test(NAME integration.g1_kin_cli_vs_reference
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/g1_kin_check.py
                 --kin $<TARGET_FILE:lapsurgie-kin> --urdf ${LAPSURGIE_G1_URDF})
set_tests_properties(integration.g1_kin_cli_vs_reference PROPERTIES LABELS integration TIMEOUT 300)

# lapsurgie-replay as a program: output shape, --config, refusal of a bad file.
add_test(NAME integration.replay_cli
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/replay_cli_check.py
                 --replay $<TARGET_FILE:lapsurgie-replay>
                 --fixtures ${PROJECT_SOURCE_DIR}/tests/fixtures/replay
                 --config ${LAPSURGIE_DEFAULT_CONFIG})
set_tests_properties(integration.replay_cli PROPERTIES LABELS integration TIMEOUT 300)

# The ROS 2 interface package (packaging/ros2/lapsurgie_msgs) against the IDL
# the console is built from, field by field.
add_test(NAME unit.ros2_msgs_match_idl
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/ros2_msgs_check.py
                 --idl ${PROJECT_SOURCE_DIR}/devices/idl/lapsurgie_msgs/msg
                 --msg ${PROJECT_SOURCE_DIR}/packaging/ros2/lapsurgie_msgs/msg
                 --package-xml ${PROJECT_SOURCE_DIR}/packaging/ros2/lapsurgie_msgs/package.xml
                 --cmake ${PROJECT_SOURCE_DIR}/packaging/ros2/lapsurgie_msgs/CMakeLists.txt)
set_tests_properties(unit.ros2_msgs_match_idl PROPERTIES LABELS unit TIMEOUT 60)

# The whole control loop on one machine over real Fast DDS (issue 4): the
# headless console, lapsurgie-sim as the patient side and, for the master
# side, scripts or the independent CycloneDDS peer. Each test has its own
# DDS domain so that CTest may run them in parallel.
# The console engages only with a valid RCM calibration: the fixture makes
# one from the simulator's calibration camera with lapsurgie-calib (issue 7).
set(LAPSURGIE_TEST_CALIBRATION_DIR ${CMAKE_BINARY_DIR}/test-artifacts/calibration)
add_test(NAME integration.calibration_fixture
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/calibration_fixture.py
                 --sim $<TARGET_FILE:lapsurgie-sim> --calib $<TARGET_FILE:lapsurgie-calib>
                 --out ${LAPSURGIE_TEST_CALIBRATION_DIR})
set_tests_properties(integration.calibration_fixture PROPERTIES LABELS integration TIMEOUT 300
                     FIXTURES_SETUP calibration)
set(lapsurgie_dds_programs --sim $<TARGET_FILE:lapsurgie-sim> --console $<TARGET_FILE:lapsurgie-console>
                           --peer $<TARGET_FILE:lapsurgie-cyclone-peer>
                           --calibration-dir ${LAPSURGIE_TEST_CALIBRATION_DIR})
add_test(NAME integration.console_sim
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/console_sim_check.py
                 ${lapsurgie_dds_programs} --domain 61
                 --script ${PROJECT_SOURCE_DIR}/tests/fixtures/master/drive.jsonl
                 --config ${LAPSURGIE_DEFAULT_CONFIG})
add_test(NAME integration.link_loss
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/link_loss_check.py
                 ${lapsurgie_dds_programs} --domain 62
                 --script ${PROJECT_SOURCE_DIR}/tests/fixtures/master/move_then_acknowledge.jsonl)
set(lapsurgie_dds_tests integration.console_sim integration.link_loss)
set(domain 63)
foreach(scenario stale bad_quaternion nan)
  add_test(NAME integration.master_faults.${scenario}
           COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/master_faults_check.py
                   ${lapsurgie_dds_programs} --domain ${domain} --scenario ${scenario})
  list(APPEND lapsurgie_dds_tests integration.master_faults.${scenario})
  math(EXPR domain "${domain} + 1")
endforeach()
add_test(NAME integration.interop_cyclone_drives_console
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interop_check.py
                 ${lapsurgie_dds_programs} --domain 66 --config ${LAPSURGIE_DEFAULT_CONFIG})
list(APPEND lapsurgie_dds_tests integration.interop_cyclone_drives_console)
# The endoscope stream across a simulator crash and restart (issue 6).
add_test(NAME integration.video_sim_restart
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/video_check.py
                 ${lapsurgie_dds_programs} --domain 67)
list(APPEND lapsurgie_dds_tests integration.video_sim_restart)
# No engage without a picture; decoded frames are the headless heartbeat.
add_test(NAME integration.video_hold
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/video_hold_check.py
                 ${lapsurgie_dds_programs} --domain 69
                 --script ${PROJECT_SOURCE_DIR}/tests/fixtures/master/drive.jsonl)
list(APPEND lapsurgie_dds_tests integration.video_hold)
# Without SCHED_FIFO (rtprio 0, no CAP_SYS_NICE) the console warns at start.
add_test(NAME integration.console_not_realtime
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/realtime_check.py
                 --console $<TARGET_FILE:lapsurgie-console>
                 --calibration-dir ${LAPSURGIE_TEST_CALIBRATION_DIR} --domain 68)
list(APPEND lapsurgie_dds_tests integration.console_not_realtime)
# Real-time processes: each takes a core's worth of loop while it runs, so
# at most two of them at a time on a 2-core machine (RESOURCE_LOCK would
# serialise them all; PROCESSORS lets CTest -j plan for it).
set_tests_properties(${lapsurgie_dds_tests} PROPERTIES LABELS integration TIMEOUT 180 PROCESSORS 2
                     FIXTURES_REQUIRED calibration)

# An unauthenticated participant (the Cyclone peer's --rogue, no DDS-Security)
# against a secured simulator and console: nothing in, nothing out; then the
# same rogue against plain DDS, which it does reach (docs/security.md).
# Domains 73 (secured), 74 and 75 (the plain controls). No calibration: the
# console never engages.
add_test(NAME integration.security_rogue
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/security_rogue_check.py
                 --sim $<TARGET_FILE:lapsurgie-sim> --console $<TARGET_FILE:lapsurgie-console>
                 --peer $<TARGET_FILE:lapsurgie-cyclone-peer> --pki $<TARGET_FILE:lapsurgie-pki>
                 --domain 73)
set_tests_properties(integration.security_rogue PROPERTIES LABELS integration TIMEOUT 120 PROCESSORS 2)

# lapsurgie-console --demo, headless and with an offscreen window: the
# console starts and stops lapsurgie-sim itself on a private domain.
add_test(NAME integration.console_demo
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/demo_check.py
                 --console $<TARGET_FILE:lapsurgie-console>)
set_tests_properties(integration.console_demo PROPERTIES LABELS "integration;gui" TIMEOUT 240 PROCESSORS 2)
include(calib_cli.cmake)
include(g1.cmake)

# The demo's window as a person sees it (--screenshot) on a 1920×1080 cart
# screen with a 3840×1080 HMD and on a 1366×768 laptop: the PNGs are kept in
# test-artifacts/screenshots for a reviewer (docs/gui.md).
add_test(NAME integration.window_screenshot
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/window_screenshot_check.py
                 --console $<TARGET_FILE:lapsurgie-console>
                 --artifacts ${CMAKE_BINARY_DIR}/test-artifacts/screenshots)
set_tests_properties(integration.window_screenshot PROPERTIES LABELS "integration;gui" TIMEOUT 240 PROCESSORS 2)
include(study.cmake)
include(sim_task_events.cmake)
include(recording.cmake)
include(soak_options.cmake)
