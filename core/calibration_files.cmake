# core/calibration: the board definition files, the calibration result files
# and the CLI's input files (issue 7), and the compiled-in shipped boards.
target_sources(lapsurgie_core PRIVATE
  src/calibration/file_rules.cpp
  src/calibration/boards_file.cpp
  src/calibration/calibration_file_intrinsics.cpp
  src/calibration/calibration_file_rcm.cpp
  src/calibration/calibration_file_registration.cpp
  src/calibration/calibration_file_io.cpp
  src/calibration/calibration_set.cpp
  src/calibration/input_files.cpp
  ${LAPSURGIE_SHIPPED_CALIBRATION_BOARDS_SOURCE}
)
