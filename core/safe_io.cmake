# core/io and core/common: files written atomically (reports, calibration
# files) and peer text made safe for reports.
target_sources(lapsurgie_core PRIVATE
  src/io/atomic_file.cpp
  src/common/sanitize_text.cpp
)
