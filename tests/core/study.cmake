# tests/core: the study's statistics, CSV files and database (docs/study.md).
target_sources(lapsurgie_core_tests PRIVATE
  study_statistics_test.cpp
  study_csv_test.cpp
  study_database_test.cpp
  study_trial_recorder_test.cpp
)
