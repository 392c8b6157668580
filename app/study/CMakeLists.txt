# lapsurgie-study: the study database from the command line, no Qt (docs/study.md).
add_executable(lapsurgie-study main.cpp study_arguments.cpp study_commands.cpp)
target_link_libraries(lapsurgie-study PRIVATE lapsurgie::core)
lapsurgie_strict_warnings(lapsurgie-study)
