# tests/core: the simulated stereo endoscope (issue 6), the calibration
# camera and targets (issue 7) and the shipped endoscope's picture (issue 18).
target_sources(lapsurgie_core_tests PRIVATE
  sim_render_camera_test.cpp
  sim_render_renderer_test.cpp
  sim_render_calibration_test.cpp
  sim_render_calibration_views_test.cpp
  sim_render_view_test.cpp
)
# The tests find the rendered targets with OpenCV's aruco, as the calibration does.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc calib3d aruco)
target_include_directories(lapsurgie_core_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lapsurgie_core_tests PRIVATE opencv_core opencv_imgproc opencv_calib3d
                                                   opencv_aruco)
