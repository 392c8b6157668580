# lapsurgie-kin against an independent NumPy implementation of kinematics.md
# and, where limits bind, against the paper's SciPy solver (bench/reference).
find_program(LAPSURGIE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME integration.kin_cli_vs_reference
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kin_cli_check.py
                 --kin $<TARGET_FILE:lapsurgie-kin> --profile ${LAPSURGIE_DEFAULT_PROFILE}
                 --check-optimum)
set_tests_properties(integration.kin_cli_vs_reference PROPERTIES LABELS integration TIMEOUT 300)

# lapsurgie-replay as a program: output shape, --config, refusal of a bad file.
add_test(NAME integration.replay_cli
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/replay_cli_check.py
                 --replay $<TARGET_FILE:lapsurgie-replay>
                 --fixtures ${PROJECT_SOURCE_DIR}/tests/fixtures/replay
                 --config ${LAPSURGIE_DEFAULT_CONFIG})
set_tests_properties(integration.replay_cli PROPERTIES LABELS integration TIMEOUT 300)
