# core: video sources of issue 6 (timestamp strip, side-by-side layout,
# video statistics, the "video" configuration section). Pure C++.
target_sources(lapsurgie_core PRIVATE
  src/video/timestamp_strip.cpp
  src/video/sbs_layout.cpp
  src/video/video_stats.cpp
  src/video/video_config.cpp
)
