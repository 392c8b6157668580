# The AppImage smoke test (issue 8): builds the AppImage from this build
# directory's install tree, checks its format and that it is self-contained,
# then runs it extract-and-run under a cleared environment (--version, the
# tools, the headless demo with its report checked).
find_program(LAPSURGIE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME integration.appimage
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/appimage_check.py
                 --build-dir ${CMAKE_BINARY_DIR}
                 --runtime $<TARGET_FILE:lapsurgie-appimage-runtime>
                 --workdir ${CMAKE_BINARY_DIR}/test-artifacts/appimage)
# mksquashfs and the demo's real-time processes take both cores; alone
# (RUN_SERIAL): the secured demo (DDS-Security, SRTP) in three window
# systems must not share the machine with other tests' simulators.
set_tests_properties(integration.appimage PROPERTIES LABELS "integration;slow" TIMEOUT 900 PROCESSORS 2
                     RUN_SERIAL TRUE)
