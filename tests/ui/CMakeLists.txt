# GUI tests: Qt Test on the real widgets, offscreen (no display needed), in
# one binary; each test class is one CTest test (label gui).
find_package(Qt6 6.4 REQUIRED COMPONENTS Test Widgets)

add_executable(test_instrument_panel test_instrument_panel.cpp)
set_target_properties(test_instrument_panel PROPERTIES AUTOMOC ON)
target_link_libraries(test_instrument_panel PRIVATE Qt6::Test Qt6::Widgets lapsurgie::ui)
lapsurgie_strict_warnings(test_instrument_panel)

add_test(NAME gui.instrument_panel COMMAND test_instrument_panel)
set_tests_properties(gui.instrument_panel PROPERTIES
  LABELS gui
  ENVIRONMENT QT_QPA_PLATFORM=offscreen
  TIMEOUT 120)

add_executable(lapsurgie_gui_tests gui_test_main.cpp gui_test_registry.hpp recording_control.hpp
                                   recording_control.cpp)
set_target_properties(lapsurgie_gui_tests PROPERTIES AUTOMOC ON)
target_include_directories(lapsurgie_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lapsurgie_gui_tests PRIVATE Qt6::Test Qt6::Widgets lapsurgie::ui)
lapsurgie_strict_warnings(lapsurgie_gui_tests)
set(LAPSURGIE_GUI_ARTIFACTS ${CMAKE_BINARY_DIR}/test-artifacts/gui)

# lapsurgie_gui_test(NAME gui.plots CLASS PlotsTest [LABELS extra] [SCREENS file.json])
# SCREENS: the offscreen platform's screens (names, sizes, DPI) from a file.
function(lapsurgie_gui_test)
  cmake_parse_arguments(ARG "" "NAME;CLASS;SCREENS" "LABELS" ${ARGN})
  set(platform offscreen)
  if(ARG_SCREENS)
    set(platform "offscreen:configfile=${CMAKE_CURRENT_SOURCE_DIR}/${ARG_SCREENS}")
  endif()
  add_test(NAME ${ARG_NAME} COMMAND lapsurgie_gui_tests ${ARG_CLASS})
  set_tests_properties(${ARG_NAME} PROPERTIES
    LABELS "gui;${ARG_LABELS}"
    ENVIRONMENT "QT_QPA_PLATFORM=${platform};LAPSURGIE_TEST_ARTIFACTS=${LAPSURGIE_GUI_ARTIFACTS}"
    TIMEOUT 120)
endfunction()

# Each area lists its own test files (one owner per fragment).
include(panels.cmake)
include(plots.cmake)
include(settings.cmake)
include(master_pad.cmake)
include(video.cmake)
include(calibration.cmake)
include(robot_panel.cmake)
include(console.cmake)
include(study.cmake)
include(review.cmake)
