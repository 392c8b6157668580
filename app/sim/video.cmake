# app/sim: the rendered stereo endoscope stream of issue 6 (--video-port), the
# calibration camera's stream and the offline calibration views of issue 7.
target_sources(lapsurgie-sim PRIVATE
  video_stream.cpp
  calibration_views_writer.cpp
)
# PNG output of --write-calibration-views (the only image files the simulator writes).
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgcodecs)
target_include_directories(lapsurgie-sim SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lapsurgie-sim PRIVATE opencv_core opencv_imgcodecs)
