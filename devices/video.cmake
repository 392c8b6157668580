# devices/video: stereo sources, the H.264 sender and replay (GStreamer, private).
pkg_check_modules(GSTREAMER_VIDEO REQUIRED IMPORTED_TARGET gstreamer-video-1.0>=1.22 gstreamer-rtp-1.0>=1.22)
target_sources(lapsurgie_devices PRIVATE
  src/video/gst_handles.cpp
  src/video/pipeline_descriptions.cpp
  src/video/mapped_sample.cpp
  src/video/stream_probes.cpp
  src/video/source_health.cpp
  src/video/gst_stereo_source.cpp
  src/video/gst_stereo_source_recording.cpp
  src/video/h264_recorder.cpp
  src/video/recorded_video.cpp
  src/video/stereo_source.cpp
  src/video/h264_sender.cpp
  src/video/h264_replay.cpp
  src/video/srtp_key.cpp
  src/video/srtp_session.cpp
)
target_link_libraries(lapsurgie_devices PRIVATE PkgConfig::GSTREAMER_VIDEO)
