# core/calibration (issue 7): detection, the calibration maths, the capture
# sessions and the synthetic views with known truth. OpenCV calib3d + aruco.
target_sources(lapsurgie_core PRIVATE
  src/calibration/opencv_bridge.cpp
  src/calibration/pose_statistics.cpp
  src/calibration/board_geometry.cpp
  src/calibration/image.cpp
  src/calibration/utc_time.cpp
  src/calibration/detection.cpp
  src/calibration/board_pose.cpp
  src/calibration/intrinsics_solver.cpp
  src/calibration/rcm_solver.cpp
  src/calibration/hand_eye_solver.cpp
  src/calibration/synthetic_views.cpp
  src/calibration/session_checks.cpp
  src/calibration/intrinsics_session.cpp
  src/calibration/rcm_session.cpp
  src/calibration/registration_session.cpp
)
target_link_libraries(lapsurgie_core PRIVATE opencv_imgproc)
