# core/recording: the rosbag2 sqlite3 writer and reader, the session journal (docs/recording.md).
# SQLite::SQLite3 is found by study.cmake (included before this file).
target_sources(lapsurgie_core PRIVATE
  src/recording/sqlite_file.cpp
  src/recording/yaml_subset.cpp
  src/recording/bag_metadata.cpp
  src/recording/bag_writer.cpp
  src/recording/bag_reader.cpp
  src/recording/session_journal.cpp
)
target_link_libraries(lapsurgie_core PRIVATE SQLite::SQLite3)
