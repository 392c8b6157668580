# The study's programs (docs/study.md): lapsurgie-study against SciPy and a
# kill -9 of a writer; each part has its own fragment.
include(${CMAKE_CURRENT_LIST_DIR}/study_stats.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/study_cli.cmake)
