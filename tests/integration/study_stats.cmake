# lapsurgie-study report against SciPy (docs/study.md): a seeded independent
# data set imported and reported in json, csv and markdown.
add_test(NAME integration.study_vs_scipy
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/study_scipy_check.py
                 --study $<TARGET_FILE:lapsurgie-study>
                 --work ${CMAKE_CURRENT_BINARY_DIR}/study_vs_scipy)
set_tests_properties(integration.study_vs_scipy PROPERTIES LABELS integration TIMEOUT 120)
