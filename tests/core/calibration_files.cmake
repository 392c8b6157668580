# tests/core: the calibration board definitions, result files and the CLI's
# input files (issue 7).
target_sources(lapsurgie_core_tests PRIVATE
  calibration_boards_file_test.cpp
  calibration_files_test.cpp
  calibration_set_test.cpp
)
