# tests/core: video sources of issue 6 (timestamp strip, side-by-side layout,
# video statistics, the "video" configuration section).
target_sources(lapsurgie_core_tests PRIVATE
  video_timestamp_strip_test.cpp
  video_sbs_layout_test.cpp
  video_stats_test.cpp
  video_config_test.cpp
)
