# tests/devices: peer text sanitised at the DDS conversions. The
# conversions are private to devices; this test reads them directly.
target_sources(lapsurgie_devices_tests PRIVATE peer_text_test.cpp)
target_include_directories(lapsurgie_devices_tests PRIVATE ${PROJECT_SOURCE_DIR}/devices/src)
