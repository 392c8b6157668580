# recording: a demo run recorded and read back independently, kill -9, replay (docs/recording.md).

# The independent rosbag2 reader the recording tests use (rosbag2_reader.py):
# a hand-built bag in rosbag2 Humble's layout decoded, metadata checks that
# must refuse wrong counts and times, a killed writer's WAL, types vs the IDL.
add_test(NAME integration.rosbag2_reader_selftest
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/rosbag2_reader_selftest.py
                 --work ${CMAKE_CURRENT_BINARY_DIR}/rosbag2_reader_selftest
                 --idl ${PROJECT_SOURCE_DIR}/devices/idl)
set_tests_properties(integration.rosbag2_reader_selftest PROPERTIES LABELS integration TIMEOUT 60)

# A headless demo recorded and read back, then replayed; kill -9 while recording.
add_test(NAME integration.recording_demo
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/recording_demo_check.py
                 --console $<TARGET_FILE:lapsurgie-console>
                 --replay $<TARGET_FILE:lapsurgie-replay>)
set_tests_properties(integration.recording_demo PROPERTIES LABELS integration PROCESSORS 2 TIMEOUT 420)
add_test(NAME integration.recording_kill
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/recording_kill_check.py
                 --console $<TARGET_FILE:lapsurgie-console>)
set_tests_properties(integration.recording_kill PROPERTIES LABELS integration PROCESSORS 2 TIMEOUT 240)
# The same with the window (offscreen): --demo --record DIR, its video from the window's feed, then --review DIR.
add_test(NAME integration.recording_window
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/recording_window_check.py
                 --console $<TARGET_FILE:lapsurgie-console>
                 --replay $<TARGET_FILE:lapsurgie-replay>)
set_tests_properties(integration.recording_window PROPERTIES LABELS "integration;gui" PROCESSORS 2 TIMEOUT 420)
