# The headless console's options for bench/soak.py: --stats-every and
# --acknowledge-on-sigusr1, on the demo (the simulator as its child).
add_test(NAME integration.console_stats_every
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/console_stats_check.py
                 --console $<TARGET_FILE:lapsurgie-console> --domain 93)
set_tests_properties(integration.console_stats_every PROPERTIES LABELS integration TIMEOUT 180 PROCESSORS 2)
