# app/sim: the rendered stereo endoscope stream of issue 6 (--video-port).
target_sources(lapsurgie-sim PRIVATE
  video_stream.cpp
)
