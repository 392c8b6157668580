# lapsurgie-study import/export and a kill -9 of a trial writer (docs/study.md).
add_executable(lapsurgie-study-writer ${CMAKE_CURRENT_LIST_DIR}/study_writer.cpp)
target_link_libraries(lapsurgie-study-writer PRIVATE lapsurgie::core)
lapsurgie_strict_warnings(lapsurgie-study-writer)

add_test(NAME integration.study_cli
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/study_cli_check.py
                 --study $<TARGET_FILE:lapsurgie-study>)
# Kills the writer with SIGKILL at random moments (the seed is printed; pass
# --seed to repeat a run) and checks that every announced trial survived.
add_test(NAME integration.study_kill9
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/study_kill_check.py
                 --writer $<TARGET_FILE:lapsurgie-study-writer>
                 --study $<TARGET_FILE:lapsurgie-study>)
set_tests_properties(integration.study_cli integration.study_kill9 PROPERTIES
                     LABELS integration TIMEOUT 180)
