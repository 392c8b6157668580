# tests/devices: the console's publisher thread (devices/src/session, private
# to devices): the loop's offer never waits for a stuck write.
target_sources(lapsurgie_devices_tests PRIVATE command_publisher_test.cpp)
target_include_directories(lapsurgie_devices_tests PRIVATE ${PROJECT_SOURCE_DIR}/devices/src)
