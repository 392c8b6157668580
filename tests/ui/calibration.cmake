# tests/ui/calibration: the three calibration wizards walked page by page
# on synthetic views with known truth (core synthetic.hpp), and their frame
# source from the video feed.
target_sources(lapsurgie_gui_tests PRIVATE
  test_calibration_frames.hpp
  test_calibration_intrinsics.cpp
  test_calibration_rcm.cpp
  test_calibration_registration.cpp
  test_calibration_source.cpp
)
lapsurgie_gui_test(NAME gui.calibration_intrinsics CLASS CalibrationIntrinsicsWizardTest)
lapsurgie_gui_test(NAME gui.calibration_rcm CLASS CalibrationRcmWizardTest)
lapsurgie_gui_test(NAME gui.calibration_registration CLASS CalibrationRegistrationWizardTest)
lapsurgie_gui_test(NAME gui.calibration_source CLASS CalibrationSourceTest)
