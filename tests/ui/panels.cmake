# panels: GUI tests of this area (target_sources on lapsurgie_gui_tests, lapsurgie_gui_test(...)).
target_sources(lapsurgie_gui_tests PRIVATE
  test_arms_panel.cpp
  test_controls_panel.cpp
  test_events_panel.cpp
  test_link_panel.cpp
)
lapsurgie_gui_test(NAME gui.arms_panel CLASS ArmsPanelTest)
lapsurgie_gui_test(NAME gui.controls_panel CLASS ControlsPanelTest)
lapsurgie_gui_test(NAME gui.keyboard_pedals CLASS KeyboardPedalsTest)
lapsurgie_gui_test(NAME gui.events_panel CLASS EventsPanelTest)
lapsurgie_gui_test(NAME gui.link_panel CLASS LinkPanelTest)
