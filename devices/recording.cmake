# devices/recording: the session recorder (DDS readers, telemetry, journal,
# video frames into a rosbag2 bag) and the reader of a recording (docs/recording.md).
target_sources(lapsurgie_devices PRIVATE
  src/recording/message_codec.cpp
  src/recording/dds_taps.cpp
  src/recording/session_recorder.cpp
  src/recording/recording_reader.cpp
)
