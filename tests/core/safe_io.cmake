# tests/core: the atomic file writer, peer text sanitising and the bounds on
# positions in files.
target_sources(lapsurgie_core_tests PRIVATE
  io_atomic_file_test.cpp
  sanitize_text_test.cpp
  position_bounds_test.cpp
)
