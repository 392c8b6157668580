# tests/devices: the session recorder on real Fast DDS (domains 229-232) and the reader.
target_sources(lapsurgie_devices_tests PRIVATE
  recording_recorder_test.cpp
  recording_dds_test.cpp
  recording_reader_test.cpp
)
target_include_directories(lapsurgie_devices_tests PRIVATE ${PROJECT_SOURCE_DIR}/devices/src)
