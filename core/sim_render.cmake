# core/sim: the simulated stereo endoscope (issue 6): camera model and renderer;
# the calibration camera's view and the calibration targets (issue 7).
target_sources(lapsurgie_core PRIVATE
  src/sim/stereo_camera.cpp
  src/sim/endoscope_renderer.cpp
  src/sim/endoscope_renderer_geometry.cpp
  src/sim/endoscope_renderer_shadows.cpp
  src/sim/calibration_targets.cpp
  src/sim/calibration_target_faces.cpp
  src/sim/calibration_views.cpp
)
# imgproc (fillConvexPoly, resize) is a dependency of calib3d anyway.
target_link_libraries(lapsurgie_core PRIVATE opencv_imgproc)
