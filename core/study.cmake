# core/study: the peg-transfer study's data, database, CSV files and
# statistics (docs/study.md). SQLite (Debian's libsqlite3) and Boost.Math's
# Student's t distribution (header-only, Debian's libboost-dev) stay private.
find_package(SQLite3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
target_sources(lapsurgie_core PRIVATE
  src/study/study_types.cpp
  src/study/study_statistics.cpp
  src/study/study_report.cpp
  src/study/study_csv.cpp
  src/study/study_database.cpp
  src/study/study_sqlite.cpp
  src/study/trial_recorder.cpp
)
target_link_libraries(lapsurgie_core PRIVATE SQLite::SQLite3 Boost::headers)
