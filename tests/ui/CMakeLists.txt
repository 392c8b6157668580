# GUI tests: Qt Test on the real widgets, offscreen (no display needed).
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
