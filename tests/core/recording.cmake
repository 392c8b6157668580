# tests/core: the bag writer and reader, the journal (docs/recording.md).
find_package(SQLite3 REQUIRED)  # the tests read the .db3 files with SQLite's C API directly
target_sources(lapsurgie_core_tests PRIVATE
  recording_bag_writer_test.cpp
  recording_bag_reader_test.cpp
  recording_journal_test.cpp
)
target_link_libraries(lapsurgie_core_tests PRIVATE SQLite::SQLite3)
