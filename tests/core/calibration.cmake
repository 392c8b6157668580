# Core calibration maths tests (issue 7): detection, solvers and sessions on
# synthetic views with known truth.
target_sources(lapsurgie_core_tests PRIVATE
  calibration_geometry_test.cpp
  calibration_detection_test.cpp
  calibration_accuracy_test.cpp
  calibration_sessions_test.cpp
)
