# lapsurgie-calib on synthetic image folders with known truth (issue 7):
# calib_views_writer renders the datasets, calib_cli_check.py runs the CLI on
# them and compares with the truth; also the refusals.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgcodecs)
add_executable(calib_views_writer ${PROJECT_SOURCE_DIR}/tests/core/calib_views_writer.cpp)
target_include_directories(calib_views_writer SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(calib_views_writer PRIVATE lapsurgie::core opencv_core opencv_imgcodecs)
lapsurgie_strict_warnings(calib_views_writer)

add_test(NAME integration.calib_cli
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/calib_cli_check.py
                 --calib $<TARGET_FILE:lapsurgie-calib>
                 --writer $<TARGET_FILE:calib_views_writer>
                 --work ${CMAKE_CURRENT_BINARY_DIR}/calib_cli)
set_tests_properties(integration.calib_cli PROPERTIES LABELS integration TIMEOUT 300)
