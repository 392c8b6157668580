# lapsurgie-sim's task events end to end (docs/study.md "Task events on DDS"):
# the headless console plays the demo on domain 77 until a ring is placed.
add_test(NAME integration.sim_task_events
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sim_task_events_check.py
                 --sim $<TARGET_FILE:lapsurgie-sim> --console $<TARGET_FILE:lapsurgie-console>
                 --calibration-dir ${LAPSURGIE_TEST_CALIBRATION_DIR} --domain 77)
set_tests_properties(integration.sim_task_events PROPERTIES LABELS integration TIMEOUT 240 PROCESSORS 2
                     FIXTURES_REQUIRED calibration)
