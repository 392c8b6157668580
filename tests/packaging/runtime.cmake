# The AppImage runtime as a program (packaging/appimage/runtime): ELF form,
# flags, extraction, extract-and-run, FUSE mode (or its fallback), errors.
# Included from tests/CMakeLists.txt; needs squashfs-tools (mksquashfs).
find_program(LAPSURGIE_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME integration.appimage_runtime
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/runtime_check.py
                 --runtime $<TARGET_FILE:lapsurgie-appimage-runtime>
                 --workdir ${CMAKE_BINARY_DIR}/test-artifacts/appimage-runtime)
set_tests_properties(integration.appimage_runtime PROPERTIES LABELS integration TIMEOUT 300)
