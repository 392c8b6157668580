# The network-fault suite (label integration;slow): see README.md here.
# The console and the simulator in two network namespaces, the link between
# them impaired by tc netem where the kernel has it, else by netfault_bridge
# (AF_PACKET frames re-sent after the impairment). Needs root (CI has it);
# skips (77) otherwise. DDS domains 80-84, one per scenario.
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  return()
endif()
add_executable(netfault_bridge netfault_bridge.cpp)
target_compile_features(netfault_bridge PRIVATE cxx_std_20)

find_program(LAPSURGIE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME integration.netfault
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/netfault_check.py
                 --sim $<TARGET_FILE:lapsurgie-sim> --console $<TARGET_FILE:lapsurgie-console>
                 --bridge $<TARGET_FILE:netfault_bridge>
                 --calibration-dir ${CMAKE_BINARY_DIR}/test-artifacts/calibration
                 --config ${LAPSURGIE_DEFAULT_CONFIG} --domain-base 80
                 --results ${CMAKE_BINARY_DIR}/test-artifacts/netfault/results.json)
# RUN_SERIAL: five scenarios of real processes with video; timing-sensitive
# deadlines (50 ms) should not share the two cores with other tests.
set_tests_properties(integration.netfault PROPERTIES LABELS "integration;slow" TIMEOUT 600
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE FIXTURES_REQUIRED calibration)
