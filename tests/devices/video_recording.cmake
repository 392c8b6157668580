# tests/devices: H.264 recording from the RTP source and reading it back
# (docs/recording.md "Video"); UDP ports 56040 + n.
target_sources(lapsurgie_devices_tests PRIVATE
  video_recording_test.cpp
)
