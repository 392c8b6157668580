# tests/devices: video sources of issue 6 (GStreamer end to end: test
# pattern, side-by-side split, absent cameras, RTP/H.264 on loopback with the
# real x264 encoder and libav decoder; UDP ports 56000 + n), and SRTP on
# that path (srtpenc/srtpdec; UDP ports 56020 + n) with the key file rules.
target_sources(lapsurgie_devices_tests PRIVATE
  video_recorder.hpp
  video_source_test.cpp
  video_rtp_test.cpp
  video_source_health_test.cpp
  video_callback_boundary_test.cpp
  video_srtp_test.cpp
)
# The health model is private to devices: its test reads the header there.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPSURGIE_TEST_GST_VIDEO REQUIRED IMPORTED_TARGET gstreamer-video-1.0>=1.22)
target_include_directories(lapsurgie_devices_tests PRIVATE ${PROJECT_SOURCE_DIR}/devices/src)
target_link_libraries(lapsurgie_devices_tests PRIVATE PkgConfig::LAPSURGIE_TEST_GST_VIDEO)
