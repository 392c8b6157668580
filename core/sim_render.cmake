# core/sim: the simulated stereo endoscope (issue 6): camera model and renderer.
target_sources(lapsurgie_core PRIVATE
  src/sim/stereo_camera.cpp
  src/sim/endoscope_renderer.cpp
  src/sim/endoscope_renderer_geometry.cpp
)
# imgproc (fillConvexPoly, resize) is a dependency of calib3d anyway.
target_link_libraries(lapsurgie_core PRIVATE opencv_imgproc)
